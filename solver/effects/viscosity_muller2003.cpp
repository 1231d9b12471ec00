// Viscosity after Mueller, Charypar & Gross 2003, "Particle-based fluid simulation for interactive
// applications", eq. (22): a_i += nu sum_j (m_j / rho_j) (v_j - v_i) lap W_visc(r_ij), with their
// viscosity kernel's Laplacian 45 / (pi h^6) (h - r). Symmetric in i and j up to the volumes, so it
// damps relative motion without creating net momentum. Stable for dt <= 0.125 h^2 / nu (explicit
// diffusion limit, Monaghan 1992). Uses no columns of its own. The step normally fuses it into the
// pressure-force pass (Effect::fusedViscosity, same formula in passes/sph_passes.cpp); apply() is the
// stand-alone pass, used by tests to check the fused sum.
#include <algorithm>

#include "effects/effect.h"
#include "grid/cell_gather.h"

namespace sph {
namespace {

class ViscosityMuller2003 final : public Effect {
 public:
  explicit ViscosityMuller2003(float inNu) : m_nu(inNu) {}
  const char* type() const override { return "viscosity"; }
  EffectStage stage() const override { return EffectStage::Forces; }
  float maxTimeStep(float inH) const override { return m_nu > 0.0f ? 0.125f * inH * inH / m_nu : 1e30f; }
  float fusedViscosity() const override { return m_nu; }

  void apply(const EffectContext& inCtx) override { run<simd::FloatW>(inCtx); }

 private:
  template <class F>
  void run(const EffectContext& inCtx) const {
    const FluidView& v = inCtx.view;
    const ViscosityLaplacian lap(inCtx.h);
    const float nu = m_nu;
    inCtx.pool.parallelFor(v.n, kPassBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
      CellGather<F, 4> gather(inCtx.grid, v.x, v.y, v.z, {v.vol, v.vx, v.vy, v.vz});
      for (uint32_t i = inBegin; i < inEnd;) {
        const uint32_t groupEnd = gather.gather(i, inEnd);
        for (; i < groupEnd; ++i) {
          const F vxi(v.vx[i]), vyi(v.vy[i]), vzi(v.vz[i]);
          F sx(0.0f), sy(0.0f), sz(0.0f);
          gather.forEachChunk(v.x[i], v.y[i], v.z[i], [&](uint32_t inK, auto inMask, F, F, F, F inR2) {
            const F k = simd::select(inMask, simd::load<F>(gather.col(0) + inK) * lap.lap(simd::sqrt(inR2)), F(0.0f));
            sx = simd::fma(k, simd::load<F>(gather.col(1) + inK) - vxi, sx);
            sy = simd::fma(k, simd::load<F>(gather.col(2) + inK) - vyi, sy);
            sz = simd::fma(k, simd::load<F>(gather.col(3) + inK) - vzi, sz);
          });
          v.ax[i] += nu * simd::reduceAdd(sx);
          v.ay[i] += nu * simd::reduceAdd(sy);
          v.az[i] += nu * simd::reduceAdd(sz);
        }
      }
    });
  }
  float m_nu;
};

}  // namespace

std::unique_ptr<Effect> makeViscosityMuller2003(const std::vector<float>& inValues, ParticleStore&) {
  return std::make_unique<ViscosityMuller2003>(inValues.at(0));
}

}  // namespace sph
