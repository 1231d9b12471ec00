// The WCSPH passes and the integration both solvers share, each a SIMD kernel over fixed particle blocks (Becker & Teschner 2007; notation of
// Koschier et al. 2019):
//
//   computeDensity       rho_i = sum_j m_j W_ij + rho0 sum_walls Phi(d)          (tutorial eq. 8 + walls)
//   computePressureTait  p_i = B ((rho_i / rho0)^gamma - 1), clamped at 0         (B&T 2007 eq. 7)
//   computePressureAcc   a_i = g - sum_j m_j (p_i/rho_i^2 + p_j/rho_j^2) grad W_ij
//                              - rho0 (p_i/rho_i^2) sum_walls Phi'(d) n          (B&T 2007 eq. 6; walls)
//   measureMotion        max |v|^2, |a|^2 and rho over fixed blocks, reduced in block order (for the CFL step)
//   integrateVelocity / integratePosition   symplectic Euler: v += dt a, then x += dt v
//
// The contacts with the solids are colliders/collide.h; DFSPH uses these passes' motion, acceleration and
// integration loops too.
// Templates over the batch type F and kernel K; sph_passes.cpp instantiates Float1 and FloatW for both
// kernels, so tests can check width W against width 1.
#pragma once

#include <cstdint>
#include <vector>

#include "colliders/collider.h"
#include "colliders/near_walls.h"
#include "core/parallel.h"
#include "grid/cell_grid.h"
#include "passes/fluid_view.h"

namespace sph {

/// The walls as the density and pressure passes see them.
struct WallSet {
  const std::vector<Primitive>* prims = nullptr;
  const WallKernelTable* table = nullptr;
  float rho0 = 1000.0f;
  float h = 0.0f;
  float* clearance = nullptr;  ///< when set, the density pass writes each particle's wall clearance
  NearWalls* nearWalls = nullptr;  ///< when set, it writes each particle's wall pieces within h (EffectNeeds::nearWalls)
};

template <class F, class K>
void computeDensity(const TaskPool& inPool, const CellGrid& inGrid, const K& inKernel, const WallSet& inWalls,
                    const FluidView& ioV);

/// Tait equation of state; inGamma is an integer exponent 1..7. Also writes p / rho^2 and V = m / rho.
void computePressureTait(const TaskPool& inPool, const FluidView& ioV, float inRho0, float inB, int inGamma);

/// inNu > 0 also sums Mueller 2003 viscosity nu sum_j V_j (v_j - v_i) lap W_ij in the same neighbour walk.
template <class F, class K>
void computePressureAcc(const TaskPool& inPool, const CellGrid& inGrid, const K& inKernel, const WallSet& inWalls,
                        Vec3 inGravity, float inNu, const FluidView& ioV);

/// Largest squared speed, squared acceleration and density.
struct Motion {
  float maxV2 = 0.0f, maxA2 = 0.0f, maxRho = 0.0f;
};
Motion measureMotion(const TaskPool& inPool, const FluidView& inV);

/// a_i = g for every particle (the start of DFSPH's non-pressure forces).
void setAcceleration(const TaskPool& inPool, const FluidView& ioV, Vec3 inG);
void integrateVelocity(const TaskPool& inPool, const FluidView& ioV, float inDt);
void integratePosition(const TaskPool& inPool, const FluidView& ioV, float inDt);

}  // namespace sph
