// sumVelocityDifferences: the neighbour sum that viscosity and XSPH share,
//     s_i = sum_j V_j w(r_ij) (v_j - v_i),
// over packed per-cell candidates (CellGather), with a radial weight w chosen by the effect (Mueller's
// viscosity Laplacian, or the smoothing kernel for XSPH). inOut(i, sx, sy, sz) receives each particle's sum.
#pragma once

#include "effects/effect.h"
#include "grid/cell_gather.h"

namespace sph {

template <class F, class Weight, class Out>
void sumVelocityDifferences(const EffectContext& inCtx, const Weight& inWeight, const Out& inOut) {
  const FluidView& v = inCtx.view;
  inCtx.pool.parallelFor(v.n, kPassBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    CellGather<F, 4> gather(inCtx.grid, v.x, v.y, v.z, {v.vol, v.vx, v.vy, v.vz});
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
