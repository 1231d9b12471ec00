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
    const float phi = wallTerm(inWalls, ioV.x[inI], ioV.y[inI], ioV.z[inI], grad, clearance);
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

CollideResult collide(const TaskPool& inPool, const std::vector<Primitive>& inPrims, float inRadius, float inDt,
                      const FluidView& ioV, const float* inClearance) {
  constexpr uint32_t kBlock = 512;
  // A particle's distance to any solid falls by at most lipschitz * |move| + jump over the step's move
  // |x_end - x_start| = dt |v| (the positions moved only by integratePosition since the density pass).
  float lipschitz = 0.0f, jump = 0.0f;
  for (const Primitive& p : inPrims) lipschitz = std::max(lipschitz, p.lipschitz()), jump = std::max(jump, p.jump());
  std::vector<CollideResult> blocks(TaskPool::blockCount(ioV.n, kBlock));
  inPool.parallelFor(ioV.n, kBlock, [&](uint32_t inBlock, uint32_t inBegin, uint32_t inEnd, uint32_t) {
    CollideResult r;
    // The velocity response at a contact with normal n: keep restitution * |vn| outwards; tangentially a
    // Coulomb-like loss proportional to the normal impulse, never reversing the sliding direction.
    // Velocities relative to the solid's own (a moving mesh's wall velocity).
    auto respond = [&](uint32_t inI, const Primitive& inP, Vec3 inN) {
      const Vec3 w = inP.velocityAt({ioV.x[inI], ioV.y[inI], ioV.z[inI]});
      const float rx = ioV.vx[inI] - w.x, ry = ioV.vy[inI] - w.y, rz = ioV.vz[inI] - w.z;
      const float vn = rx * inN.x + ry * inN.y + rz * inN.z;
      if (vn >= 0.0f) return;
      const float tx = rx - vn * inN.x, ty = ry - vn * inN.y, tz = rz - vn * inN.z;
      const float vt = std::sqrt(tx * tx + ty * ty + tz * tz);
      const float impulse = (1.0f + inP.restitution) * -vn;
      const float keep = vt > 0.0f ? std::max(0.0f, 1.0f - inP.friction * impulse / vt) : 0.0f;
      const float vnNew = -inP.restitution * vn;
      ioV.vx[inI] = w.x + tx * keep + vnNew * inN.x;
      ioV.vy[inI] = w.y + ty * keep + vnNew * inN.y;
      ioV.vz[inI] = w.z + tz * keep + vnNew * inN.z;
    };
    // A margin for the rounding of x + dt v and of the fields' own sampling (a few float ulps of x).
    auto rounding = [&](Vec3 inX) { return 1e-6f * (std::abs(inX.x) + std::abs(inX.y) + std::abs(inX.z)) + 1e-4f * inRadius; };
    for (uint32_t i = inBegin; i < inEnd; ++i) {
      if (!(std::isfinite(ioV.x[i]) && std::isfinite(ioV.y[i]) && std::isfinite(ioV.z[i]) &&
            std::isfinite(ioV.vx[i]) && std::isfinite(ioV.vy[i]) && std::isfinite(ioV.vz[i]))) {
        ++r.nonFinite;
        continue;
      }
      if (inClearance) {
        // Clear of every wall after the whole move.
        const float move = inDt * std::sqrt(ioV.vx[i] * ioV.vx[i] + ioV.vy[i] * ioV.vy[i] + ioV.vz[i] * ioV.vz[i]);
        const float margin = rounding({ioV.x[i], ioV.y[i], ioV.z[i]});
        if (inClearance[i] - lipschitz * move * 1.001f - jump - margin > inRadius) continue;
      }
      bool moved = false;
      // The first loop's mesh distances, for the first sweep while the particle has not moved (the same
      // samples; a mesh distance costs a trilinear sample and collide takes one per mesh and particle).
      constexpr std::size_t kCached = 8;
      float meshDistance[kCached];
      // Thin mesh walls first: a particle that crossed into a mesh's solid this step is put back where its path met
      // the contact distance, found by bisection between the start of the step (x - dt v, outside) and
      // now. Projecting along the field's normal instead would push a particle that passed the middle
      // of a thin shell out of its far side: through the wall.
      // The inside tests use the distance alone; only a contact needs the normal.
      for (std::size_t pi = 0; pi < inPrims.size(); ++pi) {
        const Primitive& p = inPrims[pi];
        Vec3 n;
        if (p.kind != Primitive::Kind::Mesh) continue;
        const float d0 = p.distanceOnly(ioV.x[i], ioV.y[i], ioV.z[i]);
        if (pi < kCached) meshDistance[pi] = d0;
        if (d0 - inRadius >= 0.0f) continue;
        const Vec3 now{ioV.x[i], ioV.y[i], ioV.z[i]};
        const Vec3 start = now - Vec3{ioV.vx[i], ioV.vy[i], ioV.vz[i]} * inDt;
        const float dStart = p.distanceOnly(start.x, start.y, start.z);
        if (dStart - inRadius < 0.0f) continue;  // was inside already
        // Still outside the solid, after a path too short to have been inside it on the way: entering and
        // leaving again takes at least (d_start + d_end - 2 jump) / L of path. The sweeps' projection along
        // the normal is then exact, and no bisection is needed. This is most contacts: the wall layer,
        // pressed a few micrometres in by the solve (collide cost, PROFILING.md, thirteenth session).
        const float path = length(now - start);
        if (d0 > 0.0f && dStart + d0 > p.lipschitz() * path * 1.001f + 2.0f * (p.jump() + rounding(now))) continue;
        // Bisect until the contact is known to 1e-3 of the contact distance along the path, at most 12
        // halvings (a 2 mm move, 1 m/s at 2 ms: 11).
        const int halvings = std::clamp(static_cast<int>(std::ceil(std::log2(path / (1e-3f * inRadius) + 1.0f))), 1, 12);
        float lo = 0.0f, hi = 1.0f;
        for (int k = 0; k < halvings; ++k) {
          const float mid = 0.5f * (lo + hi);
          const Vec3 q = start + (now - start) * mid;
          (p.distanceOnly(q.x, q.y, q.z) - inRadius >= 0.0f ? lo : hi) = mid;
        }
        // From the contact point the rest of the step's motion continues along the wall (its normal part
        // removed): stopping at the contact point instead froze sliding particles while they kept their
        // velocity, and the pressure that built up behind them flung fluid out of the cup (measured).
        const Vec3 q = start + (now - start) * lo;
        p.distance(q.x, q.y, q.z, n);
        const Vec3 rest = now - q;
        const Vec3 slide = q + (rest - n * dot(rest, n));
        ioV.x[i] = slide.x;
        ioV.y[i] = slide.y;
        ioV.z[i] = slide.z;
        respond(i, p, n);
        moved = true;
      }
      // A few sweeps: leaving one solid (or one face of a concave mesh corner) may enter the next; the
      // alternating projections converge geometrically in a corner (4 sweeps left a particle 0.4 um inside
      // the cup's floor-wall corner, measured).
      for (int sweep = 0; sweep < 8; ++sweep) {
        bool inside = false;
        for (std::size_t pi = 0; pi < inPrims.size(); ++pi) {
          const Primitive& p = inPrims[pi];
          const bool cached = !moved && sweep == 0 && pi < kCached && p.kind == Primitive::Kind::Mesh;
          if ((cached ? meshDistance[pi] : p.distanceOnly(ioV.x[i], ioV.y[i], ioV.z[i])) - inRadius >= 0.0f) continue;
          Vec3 n;
          const float d = p.distance(ioV.x[i], ioV.y[i], ioV.z[i], n) - inRadius;
          if (d >= 0.0f) continue;
          inside = moved = true;
          // Project to the contact distance, a hair beyond it so that rounding (and, for a mesh, the
          // trilinear field's curvature) cannot leave it inside.
          const float push = -d + (p.kind == Primitive::Kind::Mesh ? 2e-3f : 1e-6f) * inRadius;
          ioV.x[i] += n.x * push;
          ioV.y[i] += n.y * push;
          ioV.z[i] += n.z * push;
          respond(i, p, n);
        }
        if (!inside) break;
      }
      r.projected += moved ? 1u : 0u;
    }
    blocks[inBlock] = r;
  });
  CollideResult out;
  for (const CollideResult& b : blocks) {
    out.projected += b.projected;
    out.nonFinite += b.nonFinite;
  }
  return out;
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
