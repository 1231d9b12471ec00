// CellGather: the candidates of one cell, filtered and packed. Passes walk the sorted particles in groups
// that share a cell; for each group it walks the cell's 9 runs once, keeps only the candidates within h
// of the group's bounding box (none of the others can be a neighbour of any particle in the group), and
// packs their positions and the pass's other columns into contiguous scratch arrays:
//
//   runs   |-- 26 --|-- 24 --|-- 27 --| ... 9 runs, ~206 candidates, a W-lane tail per run
//   packed |------------- ~150 candidates -------------| one tail per particle
//
// Every particle of the group then loops over the packed arrays: ~25 % fewer candidates and no per-run
// tail waste (10 16-lane chunks instead of 18 for a fluid at spacing h / 2), paid once per cell instead of
// once per particle. Exact: the filter is conservative and each pass still tests r < h per pair.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/force_inline.h"
#include "grid/cell_grid.h"
#include "simd/wide.h"

namespace sph {

/// Packs the filtered candidates of one cell group: positions plus kCols extra columns.
template <class F, int kCols>
class CellGather {
 public:
  static constexpr int W = simd::Traits<F>::kWidth;

  CellGather(const CellGrid& inGrid, const float* inX, const float* inY, const float* inZ,
             std::array<const float*, kCols> inCols)
      : m_grid(inGrid), m_x(inX), m_y(inY), m_z(inZ), m_cols(inCols) {}

  /// Gathers for the group of particles starting at inBegin that share its cell (stopping at inEnd);
  /// returns the end of the group.
  SPH_FORCE_INLINE uint32_t gather(uint32_t inBegin, uint32_t inEnd) {
    float lo[3] = {m_x[inBegin], m_y[inBegin], m_z[inBegin]}, hi[3] = {lo[0], lo[1], lo[2]};
    uint32_t groupEnd = inBegin + 1;
    auto grow = [&](uint32_t inI) {
      lo[0] = std::min(lo[0], m_x[inI]), hi[0] = std::max(hi[0], m_x[inI]);
      lo[1] = std::min(lo[1], m_y[inI]), hi[1] = std::max(hi[1], m_y[inI]);
      lo[2] = std::min(lo[2], m_z[inI]), hi[2] = std::max(hi[2], m_z[inI]);
    };
    NeighborRuns runs;
    if (m_grid.collisionFree()) {
      // One cell per key: the group is the run of equal sorted keys.
      const uint32_t* keys = m_grid.sortedKeys();
      const uint32_t key = keys[inBegin];
      while (groupEnd < inEnd && keys[groupEnd] == key) grow(groupEnd++);
      runs = m_grid.runsForKey(key);
    } else {
      const CellCoord cell = m_grid.cellOf(m_x[inBegin], m_y[inBegin], m_z[inBegin]);
      while (groupEnd < inEnd && m_grid.cellOf(m_x[groupEnd], m_y[groupEnd], m_z[groupEnd]) == cell) grow(groupEnd++);
      runs = m_grid.runsFor(cell);
    }
    reserve(runs.candidates() + 2 * W);
    const float h2 = m_grid.radius() * m_grid.radius();
    const F lx(lo[0]), ly(lo[1]), lz(lo[2]), hx(hi[0]), hy(hi[1]), hz(hi[2]), h2w(h2), zero(0.0f);
    uint32_t n = 0;
    for (int r = 0; r < runs.count; ++r) {
      const ParticleRun run = runs.runs[r];
      for (uint32_t j = run.begin; j < run.end; j += W) {
        const F xj = simd::load<F>(m_x + j), yj = simd::load<F>(m_y + j), zj = simd::load<F>(m_z + j);
        // Distance from the candidate to the group's box, per axis (0 inside the slab).
        const F ex = simd::max(simd::max(lx - xj, xj - hx), zero);
        const F ey = simd::max(simd::max(ly - yj, yj - hy), zero);
        const F ez = simd::max(simd::max(lz - zj, zj - hz), zero);
        const auto keep = (simd::fma(ez, ez, simd::fma(ey, ey, ex * ex)) < h2w) &
                          simd::tailMask<F>(static_cast<int>(run.end - j));
        const int count = simd::compressStore(m_px.data() + n, keep, xj);
        simd::compressStore(m_py.data() + n, keep, yj);
        simd::compressStore(m_pz.data() + n, keep, zj);
        for (int c = 0; c < kCols; ++c) simd::compressStore(m_pc[c].data() + n, keep, simd::load<F>(m_cols[c] + j));
        n += static_cast<uint32_t>(count);
      }
    }
    // Sentinel lanes after the last candidate, 4 h beyond the group's box in x: every particle of the group
    // is then more than h from them (r < h fails) while all differences stay finite, so masked products
    // are exactly 0 and forEachChunk needs no tail mask. At coordinates so large that hi.x + 4h rounds back
    // to hi.x, no such sentinel exists and the tail mask is used instead.
    const float far = hi[0] + 4.0f * m_grid.radius();
    m_sentinel = far > hi[0] && std::isfinite(far);
    if (m_sentinel) {
      for (int k = 0; k < W; ++k) {
        m_px[n + k] = far;
        m_py[n + k] = lo[1];
        m_pz[n + k] = lo[2];
        for (int c = 0; c < kCols; ++c) m_pc[c][n + k] = 0.0f;
      }
    }
    m_count = n;
    return groupEnd;
  }

  uint32_t count() const { return m_count; }
  const float* x() const { return m_px.data(); }
  const float* y() const { return m_py.data(); }
  const float* z() const { return m_pz.data(); }
  const float* col(int inC) const { return m_pc[inC].data(); }

  /// Calls inFn(k, mask, dx, dy, dz, r2) for each W-lane chunk of the packed candidates of particle
  /// (xi, yi, zi), with d = x_i - x_k and mask = (r < h) & (k inside the packed range).
  template <class Fn>
  void forEachChunk(float inXi, float inYi, float inZi, Fn&& inFn) const {
    const F xi(inXi), yi(inYi), zi(inZi), h2(m_grid.radius() * m_grid.radius());
    // Whole chunks need only r < h; so does the last, partial one when sentinels pad it. Otherwise it adds
    // the tail mask (lanes past the count then hold stale but finite candidates of an earlier group).
    const uint32_t whole = m_sentinel ? (m_count + W - 1) / W * W : m_count / W * W;
    uint32_t k = 0;
    for (; k < whole; k += W) {
      const F dx = xi - simd::load<F>(m_px.data() + k);
      const F dy = yi - simd::load<F>(m_py.data() + k);
      const F dz = zi - simd::load<F>(m_pz.data() + k);
      const F r2 = simd::fma(dz, dz, simd::fma(dy, dy, dx * dx));
      inFn(k, r2 < h2, dx, dy, dz, r2);
    }
    if (k < m_count) {
      const F dx = xi - simd::load<F>(m_px.data() + k);
      const F dy = yi - simd::load<F>(m_py.data() + k);
      const F dz = zi - simd::load<F>(m_pz.data() + k);
      const F r2 = simd::fma(dz, dz, simd::fma(dy, dy, dx * dx));
      inFn(k, (r2 < h2) & simd::tailMask<F>(static_cast<int>(m_count - k)), dx, dy, dz, r2);
    }
  }

 private:
  void reserve(uint32_t inN) {
    if (m_px.size() >= inN) return;
    // Zero-filled: lanes past the packed count are read (and masked off), so they must be finite.
    const std::size_t size = std::size_t(inN) * 2;
    m_px.assign(size, 0.0f);
    m_py.assign(size, 0.0f);
    m_pz.assign(size, 0.0f);
    for (auto& c : m_pc) c.assign(size, 0.0f);
  }

  const CellGrid& m_grid;
  const float *m_x, *m_y, *m_z;
  std::array<const float*, kCols> m_cols;
  std::vector<float> m_px, m_py, m_pz;
  std::array<std::vector<float>, kCols> m_pc;
  uint32_t m_count = 0;
  bool m_sentinel = false;
};

}  // namespace sph
