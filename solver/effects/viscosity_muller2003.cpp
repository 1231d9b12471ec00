// Viscosity after Mueller, Charypar & Gross 2003, "Particle-based fluid simulation for interactive
// applications", eq. (22): a_i += nu sum_j (m_j / rho_j) (v_j - v_i) lap W_visc(r_ij), with their
// viscosity kernel's Laplacian 45 / (pi h^6) (h - r). Symmetric in i and j up to the volumes, so it
// damps relative motion without creating net momentum. Stable for dt <= 0.125 h^2 / nu (explicit
// diffusion limit, Monaghan 1992). Uses no columns of its own. It declares its exact form
// (EffectNeeds::viscosityNu), so a WCSPH step adds it inside the pressure-force pass (same formula in
// passes/sph_passes.cpp) and DFSPH runs apply() over the divergence solve's pair list.
#include <algorithm>

#include "effects/effect.h"
#include "effects/velocity_difference.h"

namespace sph {
namespace {

class ViscosityMuller2003 final : public Effect {
 public:
  explicit ViscosityMuller2003(float inNu) : m_nu(inNu) {}
  const char* type() const override { return "viscosity"; }
  EffectStage stage() const override { return EffectStage::Forces; }
  float maxTimeStep(float inH) const override { return m_nu > 0.0f ? 0.125f * inH * inH / m_nu : 1e30f; }
  EffectNeeds needs() const override { return {.neighbourVelocities = true, .viscosityNu = m_nu}; }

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
  }

 private:
  float m_nu;
};

}  // namespace

Result<std::unique_ptr<Effect>> makeViscosityMuller2003(const std::vector<float>& inValues, const EffectSetup&) {
  return std::unique_ptr<Effect>(std::make_unique<ViscosityMuller2003>(inValues.at(0)));
}

}  // namespace sph
