// forEachNeighborChunk: the one neighbour loop every SPH pass uses, so the run walk, tail mask and r < h
// test are written once. For particle i it calls fn(j, mask, dx, dy, dz, r2) for each W-lane chunk of
// candidates starting at sorted index j, with d = x_i - x_j and mask = (r < h) & (lane inside the run).
#pragma once

#include "grid/cell_grid.h"
#include "simd/wide.h"

namespace sph {

/// Calls inFn for every W-lane chunk of particle i's candidates (see file comment).
template <class F, class Fn>
inline void forEachNeighborChunk(const NeighborRuns& inRuns, const float* inX, const float* inY, const float* inZ,
                                 float inXi, float inYi, float inZi, float inH2, Fn&& inFn) {
  constexpr int W = simd::Traits<F>::kWidth;
  const F xi(inXi), yi(inYi), zi(inZi), h2(inH2);
  for (int r = 0; r < inRuns.count; ++r) {
    const ParticleRun run = inRuns.runs[r];
    for (uint32_t j = run.begin; j < run.end; j += W) {
      const F dx = xi - simd::load<F>(inX + j);
      const F dy = yi - simd::load<F>(inY + j);
      const F dz = zi - simd::load<F>(inZ + j);
      // Explicit FMAs (the build disables implicit contraction): fewer operations in the hottest loop.
      const F r2 = simd::fma(dz, dz, simd::fma(dy, dy, dx * dx));
      const auto mask = (r2 < h2) & simd::tailMask<F>(static_cast<int>(run.end - j));
      inFn(j, mask, dx, dy, dz, r2);
    }
  }
}

}  // namespace sph
