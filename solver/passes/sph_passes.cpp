// Bodies of the WCSPH passes (see sph_passes.h for the equations and their sources).
#include "passes/sph_passes.h"

#include <algorithm>
#include <cmath>

#include "grid/cell_gather.h"
#include "passes/wall_term.h"

namespace sph {

template <class F, class K>
void computeDensity(const TaskPool& inPool, const CellGrid& inGrid, const K& inKernel, const WallSet& inWalls,
                    const FluidView& ioV) {
  auto finish = [&](uint32_t inI, F inSum) {
    Vec3 grad;
    float clearance;
    const float phi = wallTerm(inWalls, ioV.x[inI], ioV.y[inI], ioV.z[inI], grad, clearance,
                               inWalls.nearWalls ? inWalls.nearWalls + inI : nullptr);
    if (inWalls.clearance) inWalls.clearance[inI] = clearance;
    ioV.rho[inI] = simd::reduceAdd(inSum) + inWalls.rho0 * phi;
    ioV.wgx[inI] = grad.x;
    ioV.wgy[inI] = grad.y;
    ioV.wgz[inI] = grad.z;
  };
  inPool.parallelFor(ioV.n, kPassBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    CellGather<F, 1> gather(inGrid, ioV.x, ioV.y, ioV.z, {ioV.m});
    for (uint32_t i = inBegin; i < inEnd;) {
      const uint32_t groupEnd = gather.gather(i, inEnd);
      const float* m = gather.col(0);
      for (; i < groupEnd; ++i) {
        F sum(0.0f);
        gather.forEachChunk(ioV.x[i], ioV.y[i], ioV.z[i], [&](uint32_t inK, auto inMask, F, F, F, F inR2) {
          // Mask the product, not a factor: a masked lane may hold any kernel value.
          sum += simd::select(inMask, simd::load<F>(m + inK) * inKernel.w(simd::sqrt(inR2)), F(0.0f));
        });
        finish(i, sum);
      }
    }
  });
}

void computePressureTait(const TaskPool& inPool, const FluidView& ioV, float inRho0, float inB, int inGamma) {
  const float invRho0 = 1.0f / inRho0;
  inPool.parallelFor(ioV.n, kStreamBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    for (uint32_t i = inBegin; i < inEnd; ++i) {
      // Clamp rho >= rho0: free-surface particles lack neighbours and would otherwise get negative
      // pressure and clump (tensile instability); B&T 2007 sec. 3.
      const float ratio = std::max(ioV.rho[i] * invRho0, 1.0f);
      float pw = ratio;
      for (int k = 1; k < inGamma; ++k) pw *= ratio;
      const float p = inB * (pw - 1.0f);
      ioV.p[i] = p;
      ioV.pOverRho2[i] = p / (ioV.rho[i] * ioV.rho[i]);
      ioV.vol[i] = ioV.m[i] / ioV.rho[i];
    }
  });
}

template <class F, class K, bool kViscous>
void pressureAccImpl(const TaskPool& inPool, const CellGrid& inGrid, const K& inKernel, const WallSet& inWalls,
                     Vec3 inGravity, float inNu, const FluidView& ioV) {
  const ViscosityLaplacian lap(inGrid.radius());
  constexpr int kCols = kViscous ? 6 : 2;
  std::array<const float*, kCols> cols;
  cols[0] = ioV.m;
  cols[1] = ioV.pOverRho2;
  if constexpr (kViscous) {
    cols[2] = ioV.vol;
    cols[3] = ioV.vx;
    cols[4] = ioV.vy;
    cols[5] = ioV.vz;
  }
  inPool.parallelFor(ioV.n, kPassBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    CellGather<F, kCols> gather(inGrid, ioV.x, ioV.y, ioV.z, cols);
    for (uint32_t i = inBegin; i < inEnd;) {
      const uint32_t groupEnd = gather.gather(i, inEnd);
      const float* m = gather.col(0);
      const float* pr = gather.col(1);
      for (; i < groupEnd; ++i) {
        const F pri(ioV.pOverRho2[i]);
        const F vxi(ioV.vx[i]), vyi(ioV.vy[i]), vzi(ioV.vz[i]);
        F ax(0.0f), ay(0.0f), az(0.0f), sx(0.0f), sy(0.0f), sz(0.0f);
        gather.forEachChunk(ioV.x[i], ioV.y[i], ioV.z[i], [&](uint32_t inK, auto inMask, F inDx, F inDy, F inDz, F inR2) {
          // Symmetric form: the pair force is equal and opposite (momentum-conserving).
          // s = -m_j (p_i/rho_i^2 + p_j/rho_j^2) dW/dr / r, so a += s * x_ij.
          const F r = simd::sqrt(inR2);
          const F g = inKernel.gradScale(r);
          const F s = simd::select(inMask, simd::load<F>(m + inK) * (pri + simd::load<F>(pr + inK)) * -g, F(0.0f));
          ax = simd::fma(s, inDx, ax);
          ay = simd::fma(s, inDy, ay);
          az = simd::fma(s, inDz, az);
          if constexpr (kViscous) {
            const F k = simd::select(inMask, simd::load<F>(gather.col(2) + inK) * lap.lap(r), F(0.0f));
            sx = simd::fma(k, simd::load<F>(gather.col(3) + inK) - vxi, sx);
            sy = simd::fma(k, simd::load<F>(gather.col(4) + inK) - vyi, sy);
            sz = simd::fma(k, simd::load<F>(gather.col(5) + inK) - vzi, sz);
          }
        });
        const float wall = -inWalls.rho0 * ioV.pOverRho2[i];
        ioV.ax[i] = inGravity.x + simd::reduceAdd(ax) + wall * ioV.wgx[i];
        ioV.ay[i] = inGravity.y + simd::reduceAdd(ay) + wall * ioV.wgy[i];
        ioV.az[i] = inGravity.z + simd::reduceAdd(az) + wall * ioV.wgz[i];
        if constexpr (kViscous) {
          ioV.ax[i] += inNu * simd::reduceAdd(sx);
          ioV.ay[i] += inNu * simd::reduceAdd(sy);
          ioV.az[i] += inNu * simd::reduceAdd(sz);
        }
      }
    }
  });
}

template <class F, class K>
void computePressureAcc(const TaskPool& inPool, const CellGrid& inGrid, const K& inKernel, const WallSet& inWalls,
                        Vec3 inGravity, float inNu, const FluidView& ioV) {
  if (inNu > 0.0f) {
    pressureAccImpl<F, K, true>(inPool, inGrid, inKernel, inWalls, inGravity, inNu, ioV);
  } else {
    pressureAccImpl<F, K, false>(inPool, inGrid, inKernel, inWalls, inGravity, 0.0f, ioV);
  }
}

Motion measureMotion(const TaskPool& inPool, const FluidView& inV) {
  constexpr uint32_t kBlock = kStreamBlock;
  std::vector<Motion> blocks(TaskPool::blockCount(inV.n, kBlock));
  inPool.parallelFor(inV.n, kBlock, [&](uint32_t inBlock, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    Motion m;
    for (uint32_t i = inBegin; i < inEnd; ++i) {
      const float v2 = inV.vx[i] * inV.vx[i] + inV.vy[i] * inV.vy[i] + inV.vz[i] * inV.vz[i];
      const float a2 = inV.ax[i] * inV.ax[i] + inV.ay[i] * inV.ay[i] + inV.az[i] * inV.az[i];
      m.maxV2 = std::max(m.maxV2, v2);
      m.maxA2 = std::max(m.maxA2, a2);
      m.maxRho = std::max(m.maxRho, inV.rho[i]);
    }
    blocks[inBlock] = m;
  });
  Motion out;
  for (const Motion& m : blocks) {
    out.maxV2 = std::max(out.maxV2, m.maxV2);
    out.maxA2 = std::max(out.maxA2, m.maxA2);
    out.maxRho = std::max(out.maxRho, m.maxRho);
  }
  return out;
}

void setAcceleration(const TaskPool& inPool, const FluidView& ioV, Vec3 inG) {
  inPool.parallelFor(ioV.n, kStreamBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    std::fill(ioV.ax + inBegin, ioV.ax + inEnd, inG.x);
    std::fill(ioV.ay + inBegin, ioV.ay + inEnd, inG.y);
    std::fill(ioV.az + inBegin, ioV.az + inEnd, inG.z);
  });
}

void integrateVelocity(const TaskPool& inPool, const FluidView& ioV, float inDt) {
  inPool.parallelFor(ioV.n, kStreamBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    for (uint32_t i = inBegin; i < inEnd; ++i) {
      ioV.vx[i] += inDt * ioV.ax[i];
      ioV.vy[i] += inDt * ioV.ay[i];
      ioV.vz[i] += inDt * ioV.az[i];
    }
  });
}

void integratePosition(const TaskPool& inPool, const FluidView& ioV, float inDt) {
  inPool.parallelFor(ioV.n, kStreamBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    for (uint32_t i = inBegin; i < inEnd; ++i) {
      ioV.x[i] += inDt * ioV.vx[i];
      ioV.y[i] += inDt * ioV.vy[i];
      ioV.z[i] += inDt * ioV.vz[i];
    }
  });
}

#define SPH_INSTANTIATE(F, K)                                                                                   \
  template void computeDensity<F, K>(const TaskPool&, const CellGrid&, const K&, const WallSet&, const FluidView&); \
  template void computePressureAcc<F, K>(const TaskPool&, const CellGrid&, const K&, const WallSet&, Vec3, float, \
                                         const FluidView&);
SPH_INSTANTIATE(simd::Float1, CubicSpline)
SPH_INSTANTIATE(simd::Float1, WendlandC2)
#if !defined(SPH_SIMD_SCALAR)
SPH_INSTANTIATE(simd::FloatX, CubicSpline)
SPH_INSTANTIATE(simd::FloatX, WendlandC2)
#endif
#undef SPH_INSTANTIATE

}  // namespace sph
