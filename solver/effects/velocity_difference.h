// sumVelocityDifferences: the neighbour sum that viscosity and XSPH share,
//     s_i = sum_j V_j w(r_ij) (v_j - v_i),
// over packed per-cell candidates (CellGather), with a radial weight w chosen by the effect (Mueller's
// viscosity Laplacian, or the smoothing kernel for XSPH). inOut(i, sx, sy, sz) receives each particle's sum.
// When the step hands a pair list that matches the state (NeighbourSource::pairList), the sum runs over its pairs instead:
// their distances and the neighbours' (v, V) records, no candidate tests and no kernel on non-neighbours.
// The list leaves out pairs at r = 0 (i itself, and exact duplicates, whose terms the cell walk adds), and
// its padding pairs (i, i, r = 0) add v_i - v_i = 0.
#pragma once

#include "effects/effect.h"
#include "grid/cell_gather.h"
#include "grid/pair_list.h"

namespace sph {

template <class F, class Weight, class Out>
void sumVelocityDifferencesListed(const EffectContext& inCtx, const Weight& inWeight, const Out& inOut) {
  constexpr int W = simd::Traits<F>::kWidth;
  const FluidView& v = inCtx.view;
  const PairList& list = *inCtx.neighbours.pairList.pairs;
  const float* rec = inCtx.neighbours.pairList.records;
  inCtx.pool.parallelFor(v.n, kListBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    const PairBlock& pairs = list.blocks[inBegin / kPassBlock];
    for (uint32_t i = inBegin; i < inEnd; ++i) {
      const F vxi(v.vx[i]), vyi(v.vy[i]), vzi(v.vz[i]);
      F sx(0.0f), sy(0.0f), sz(0.0f);
      for (uint32_t k = list.begin[i]; k < list.end[i]; k += W) {
        F vxj, vyj, vzj, volj;
        simd::loadXyzwLanes(rec, pairs.j.data() + k, vxj, vyj, vzj, volj);
        const F w = volj * inWeight(simd::load<F>(pairs.r.data() + k));
        sx = simd::fma(w, vxj - vxi, sx);
        sy = simd::fma(w, vyj - vyi, sy);
        sz = simd::fma(w, vzj - vzi, sz);
      }
      inOut(i, simd::reduceAdd(sx), simd::reduceAdd(sy), simd::reduceAdd(sz));
    }
  });
}

template <class F, class Weight, class Out>
void sumVelocityDifferences(const EffectContext& inCtx, const Weight& inWeight, const Out& inOut) {
  if (inCtx.neighbours.pairList.pairs) return sumVelocityDifferencesListed<simd::FloatP>(inCtx, inWeight, inOut);
  const FluidView& v = inCtx.view;
  inCtx.pool.parallelFor(v.n, kPassBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    CellGather<F, 4> gather(inCtx.neighbours.grid, v.x, v.y, v.z, {v.vol, v.vx, v.vy, v.vz});
    for (uint32_t i = inBegin; i < inEnd;) {
      const uint32_t groupEnd = gather.gather(i, inEnd);
      for (; i < groupEnd; ++i) {
        const F vxi(v.vx[i]), vyi(v.vy[i]), vzi(v.vz[i]);
        F sx(0.0f), sy(0.0f), sz(0.0f);
        gather.forEachChunk(v.x[i], v.y[i], v.z[i], [&](uint32_t inK, auto inMask, F, F, F, F inR2) {
          // Mask the product, not a factor: a masked lane may hold any weight.
          const F k = simd::select(inMask, simd::load<F>(gather.col(0) + inK) * inWeight(simd::sqrt(inR2)), F(0.0f));
          sx = simd::fma(k, simd::load<F>(gather.col(1) + inK) - vxi, sx);
          sy = simd::fma(k, simd::load<F>(gather.col(2) + inK) - vyi, sy);
          sz = simd::fma(k, simd::load<F>(gather.col(3) + inK) - vzi, sz);
        });
        inOut(i, simd::reduceAdd(sx), simd::reduceAdd(sy), simd::reduceAdd(sz));
      }
    }
  });
}

}  // namespace sph
