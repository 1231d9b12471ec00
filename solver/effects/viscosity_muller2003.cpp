// Viscosity after Mueller, Charypar & Gross 2003, "Particle-based fluid simulation for interactive
// applications", eq. (22): a_i += nu sum_j (m_j / rho_j) (v_j - v_i) lap W_visc(r_ij), with their
// viscosity kernel's Laplacian 45 / (pi h^6) (h - r). Symmetric in i and j up to the volumes, so it
// damps relative motion without creating net momentum. Stable for dt <= 0.125 h^2 / nu (explicit
// diffusion limit, Monaghan 1992). Uses no columns of its own. It declares its exact form
// (EffectNeeds::viscosityNu), so a WCSPH step adds it inside the pressure-force pass (same formula in
// passes/sph_passes.cpp) and DFSPH runs apply() over the divergence solve's pair list.
//
// With `walls` 1 the solids take part as no-slip walls: the same sum over the boundary particles of Akinci
// et al. 2012 (their viscous boundary force), integrated over the solid half-space behind each wall piece
// at distance d like the density's wall term, is nu L(d) (v_wall - v_i) with
//     L(d) = int_{z >= d} lap W_visc(|y|) dy = 90 / h^6 int_d^h (h - r) r (r - d) dr
// (the cap of radius r beyond the plane has area 2 pi r (r - d)); between 0 and 1 the term is scaled
// (partial slip). At 0 (the default) the walls are free-slip for the viscosity, and a dam break's front runs 8-10 % ahead of Martin & Moyce (PROFILING.md).
#include <algorithm>
#include <numbers>
#include <vector>

#include "colliders/collider.h"
#include "colliders/distance_table.h"

#include "effects/effect.h"
#include "effects/velocity_difference.h"

namespace sph {
namespace {

/// L(d) on [0, h]: the viscosity Laplacian's integral over the solid half-space behind a wall.
DistanceTable wallLaplacian(float inH) {
  const double h = inH, k = 45.0 / (std::numbers::pi * h * h * h * h * h * h);
  return DistanceTable::sample(inH, [&](double inD) { return halfSpaceVolume(inD, 0.0, h, [&](double inR) { return k * (h - inR); }); });
}

class ViscosityMuller2003 final : public Effect {
 public:
  ViscosityMuller2003(float inNu, float inWalls, const EffectSetup& inSetup)
      : m_nu(inNu), m_walls(inWalls), m_wallLaplacian(wallLaplacian(inSetup.h)) {}
  const char* type() const override { return "viscosity"; }
  EffectStage stage() const override { return EffectStage::Forces; }
  float maxTimeStep(float inH) const override { return m_nu > 0.0f ? 0.125f * inH * inH / m_nu : 1e30f; }
  EffectNeeds needs() const override {
    return {.neighbourVelocities = true, .viscosityNu = m_nu, .nearWalls = m_walls > 0.0f};
  }
  void applyBeyondFused(const EffectContext& inCtx) override {
    if (m_walls > 0.0f) applyWalls(inCtx);
  }

  void apply(const EffectContext& inCtx) override {
    using F = simd::FloatW;
    const FluidView& v = inCtx.view;
    const ViscosityLaplacian lap(inCtx.h);
    const float nu = m_nu;
    sumVelocityDifferences<F>(
        inCtx, [&](auto inR) { return lap.lap(inR); },
        [&](uint32_t inI, float inSx, float inSy, float inSz) {
          v.ax[inI] += nu * inSx;
          v.ay[inI] += nu * inSy;
          v.az[inI] += nu * inSz;
        });
    if (m_walls > 0.0f) applyWalls(inCtx);
  }

 private:
  /// nu L(d) (v_wall - v_i) for each wall piece within h, as the density pass kept them.
  void applyWalls(const EffectContext& inCtx) const {
    const FluidView& v = inCtx.view;
    if (!inCtx.nearWalls || v.n == 0) return;
    const float h = inCtx.h, nu = m_nu * m_walls;
    inCtx.pool.parallelFor(v.n, kStreamBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
      for (uint32_t i = inBegin; i < inEnd; ++i) {
        const NearWalls& near = inCtx.nearWalls[i];
        if (near.count == 0) continue;
        const Vec3 x{v.x[i], v.y[i], v.z[i]}, vi{v.vx[i], v.vy[i], v.vz[i]};
        Vec3 a{0, 0, 0};
        forEachNearWall(near, inCtx.prims, x, h, [&](std::size_t inSolid, float inD, Vec3) {
          a = a + (inCtx.prims[inSolid].velocityAt(x) - vi) * m_wallLaplacian.at(std::max(inD, 0.0f));
        });
        v.ax[i] += nu * a.x;
        v.ay[i] += nu * a.y;
        v.az[i] += nu * a.z;
      }
    });
  }

  float m_nu;
  float m_walls;  ///< 1: no-slip walls, 0: free-slip, between: the wall term scaled (partial slip)
  DistanceTable m_wallLaplacian;
};

}  // namespace

Result<std::unique_ptr<Effect>> makeViscosityMuller2003(const std::vector<float>& inValues, const EffectSetup& inSetup) {
  return std::unique_ptr<Effect>(std::make_unique<ViscosityMuller2003>(inValues.at(0), inValues.at(1), inSetup));
}

}  // namespace sph
