// The bare neighbour loop: for every particle, visit every candidate in its runs, test the distance and
// accumulate a per-particle sum. It is the density pass without the physics, so its cost is the floor of
// every SPH pass; the benchmarks and the SIMD-versus-scalar tests use it.
//
// Shape shared by all passes: the outer loop over particles i is scalar; the inner loop walks each run
// W lanes at a time with unaligned loads straight from the sorted columns; a mask covers r < h and the
// run's tail (columns are padded, so the over-read lanes are in bounds).
#pragma once

#include <cstdint>

#include "core/parallel.h"
#include "grid/cell_gather.h"
#include "grid/cell_grid.h"
#include "simd/wide.h"

namespace sph {

/// Outputs of pairSum, one entry per sorted particle.
struct PairSumOut {
  float* sum;        ///< sum over neighbours j (self included) of (h^2 - r^2)^3
  uint32_t* count;   ///< number of neighbours j with r < h (self included)
};

/// Visits every neighbour pair at lane width of F.
template <class F>
void pairSum(const TaskPool& inPool, const CellGrid& inGrid, const float* inX, const float* inY, const float* inZ,
             uint32_t inCount, PairSumOut outP) {
  const float h2 = inGrid.radius() * inGrid.radius();
  constexpr int W = simd::Traits<F>::kWidth;
  inPool.parallelFor(inCount, 2048, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    RunCache cache(inGrid);
    for (uint32_t i = inBegin; i < inEnd; ++i) {
      const NeighborRuns& nr = cache.runsAt(i, inX[i], inY[i], inZ[i]);
      const F xi(inX[i]), yi(inY[i]), zi(inZ[i]), h2w(h2);
      F sum(0.0f), count(0.0f);
      for (int r = 0; r < nr.count; ++r) {
        const ParticleRun run = nr.runs[r];
        for (uint32_t j = run.begin; j < run.end; j += W) {
          const F dx = simd::load<F>(inX + j) - xi;
          const F dy = simd::load<F>(inY + j) - yi;
          const F dz = simd::load<F>(inZ + j) - zi;
          const F r2 = dx * dx + dy * dy + dz * dz;
          const auto inside = (r2 < h2w) & simd::tailMask<F>(static_cast<int>(run.end - j));
          const F w = h2w - r2;
          sum += simd::select(inside, w * w * w, F(0.0f));
          count += simd::select(inside, F(1.0f), F(0.0f));
        }
      }
      outP.sum[i] = simd::reduceAdd(sum);
      outP.count[i] = static_cast<uint32_t>(simd::reduceAdd(count));
    }
  });
}

/// The same sums through CellGather: candidates filtered and packed once per cell.
template <class F>
void pairSumGathered(const TaskPool& inPool, const CellGrid& inGrid, const float* inX, const float* inY,
                     const float* inZ, uint32_t inCount, PairSumOut outP) {
  const float h2 = inGrid.radius() * inGrid.radius();
  inPool.parallelFor(inCount, 2048, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    CellGather<F, 0> gather(inGrid, inX, inY, inZ, {});
    const F h2w(h2);
    for (uint32_t i = inBegin; i < inEnd;) {
      const uint32_t groupEnd = gather.gather(i, inEnd);
      for (; i < groupEnd; ++i) {
        F sum(0.0f), count(0.0f);
        gather.forEachChunk(inX[i], inY[i], inZ[i], [&](uint32_t, auto inMask, F, F, F, F inR2) {
          const F w = h2w - inR2;
          sum += simd::select(inMask, w * w * w, F(0.0f));
          count += simd::select(inMask, F(1.0f), F(0.0f));
        });
        outP.sum[i] = simd::reduceAdd(sum);
        outP.count[i] = static_cast<uint32_t>(simd::reduceAdd(count));
      }
    }
  });
}

}  // namespace sph
