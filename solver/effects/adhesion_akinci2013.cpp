// Adhesion to solids (Akinci, Akinci & Teschner 2013, eq. 6-7): each wall pulls the fluid near it with
// their adhesion kernel A, which is purely attractive and acts between h/2 and h,
//
//   a_i = -beta_A sum_k Psi_k A(|x_ik|) x_ik / |x_ik|,   A(r) = 0.007 / h^3.25 (-4 r^2 / h + 6 r - 2 h)^(1/4).
//
// teapour's walls are distance fields, not boundary particles: as in the density's wall term (Akinci et
// al. 2012 integrated analytically), the boundary particles' sum becomes an integral over the solid
// half-space behind each wall piece at distance d along its normal n, with Psi = rho0 dV:
//
//   a_i = -beta_A rho0 G(d) n,   G(d) = pi int_max(h/2, d)^h A(r) r^2 (1 - d^2 / r^2) dr,
//
// tabulated once. beta_A is each collider's `adhesion` beta times gamma, the surface tension's (which must
// come first), times the ratio that makes beta = 1 a wall that pulls fluid at the rest distance s / 2 as
// hard as fluid in its place would by cohesion (the same half-space integral over C): 0 leaves the wall non-wetting (the fluid's own cohesion pulls it off, so
// drops bead), larger values wet it (measured contact angles in scenes/FORMAT.md, tests in
// tests/surface_tension_test.cpp). The fluid sees each piece the density term sees (an open box's five
// faces, a shell's nearer side), so the pull follows the same geometry that holds the fluid up.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "colliders/collider.h"
#include "colliders/distance_table.h"
#include "core/assert.h"
#include "effects/surface_tension_akinci2013.h"

namespace sph {
namespace {

/// Akinci's adhesion kernel A(r).
double adhesionKernel(double inR, double inH) {
  const double inner = -4.0 * inR * inR / inH + 6.0 * inR - 2.0 * inH;
  return inR > 0.5 * inH && inR <= inH && inner > 0.0 ? 0.007 / std::pow(inH, 3.25) * std::pow(inner, 0.25) : 0.0;
}

/// Akinci's cohesion kernel C(r), as the surface tension sums it.
double cohesionKernel(double inR, double inH) {
  const float shape = SurfaceTensionAkinci2013::cohesionShape(simd::Float1(static_cast<float>(inR / inH))).v;
  return 32.0 / (std::numbers::pi * inH * inH * inH) * shape;
}

/// G(d) on [0, h]: the half-space's pull through A, which acts from h / 2 (dimensionless: A ~ 1 / h^3).
DistanceTable adhesionPull(float inH) {
  const double h = inH;
  return DistanceTable::sample(inH, [&](double inD) {
    return halfSpacePull(inD, 0.5 * h, h, [&](double inR) { return adhesionKernel(inR, h); });
  });
}

class AdhesionAkinci2013 final : public Effect {
 public:
  AdhesionAkinci2013(const SurfaceTensionAkinci2013& inTension, const EffectSetup& inSetup)
      : m_table(adhesionPull(inSetup.h)) {
    // beta = 1: at the rest distance s / 2 the wall pulls as hard as fluid in its place would by cohesion.
    const double h = inSetup.h, d = 0.5 * inSetup.scene.fluid.spacing;
    const double fluidPull = halfSpacePull(d, 0.0, h, [&](double inR) { return cohesionKernel(inR, h); });
    const float scale = static_cast<float>(inTension.gamma() * inSetup.scene.fluid.restDensity * fluidPull / m_table.at(float(d)));
    for (const ColliderDesc& c : inSetup.scene.colliders) {
      m_wets = m_wets || c.adhesion > 0.0f;
      m_pull.push_back(scale * c.adhesion);
    }
  }
  const char* type() const override { return "adhesion"; }
  EffectStage stage() const override { return EffectStage::Forces; }
  EffectNeeds needs() const override { return {.nearWalls = true}; }

  void apply(const EffectContext& inCtx) override {
    const FluidView& v = inCtx.view;
    if (!inCtx.nearWalls || v.n == 0 || !m_wets) return;
    const float h = inCtx.h;
    inCtx.pool.parallelFor(v.n, kStreamBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
      for (uint32_t i = inBegin; i < inEnd; ++i) {
        // The density pass kept the wall pieces within h of each particle: most particles have none.
        Vec3 a{0, 0, 0};
        forEachNearWall(inCtx.nearWalls[i], inCtx.prims, {v.x[i], v.y[i], v.z[i]}, h, [&](std::size_t inSolid, float inD, Vec3 inN) {
          if (inSolid < m_pull.size() && m_pull[inSolid] > 0.0f) a = a - inN * (m_pull[inSolid] * m_table.at(std::max(inD, 0.0f)));
        });
        v.ax[i] += a.x;
        v.ay[i] += a.y;
        v.az[i] += a.z;
      }
    });
  }

 private:
  DistanceTable m_table;  ///< adhesionPull
  std::vector<float> m_pull;  ///< per collider: beta gamma rho0 [m / s^2 per unit G]
  bool m_wets = false;        ///< some collider pulls
};

}  // namespace

Result<std::unique_ptr<Effect>> makeAdhesionAkinci2013(const std::vector<float>&, const EffectSetup& inSetup) {
  const SurfaceTensionAkinci2013* tension = nullptr;
  for (const auto& e : inSetup.earlier)
    if (std::string_view(e->type()) == "surface_tension") tension = static_cast<const SurfaceTensionAkinci2013*>(e.get());
  SPH_ASSERT(tension != nullptr);  // createEffect checked the registry's `after`
  return std::unique_ptr<Effect>(std::make_unique<AdhesionAkinci2013>(*tension, inSetup));
}

}  // namespace sph
