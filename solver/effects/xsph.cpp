// XSPH velocity smoothing (Monaghan 1989, "On the problem of penetration in particle methods"; used as a
// velocity filter as in Schechter & Bridson 2012): v_i <- v_i + c sum_j (m_j / rho_j) (v_j - v_i) W_ij.
// It reads every neighbour's velocity while writing its own, so it writes into three scratch columns that
// it registers on creation (a scene without xsph has no such columns) and copies them back.
#include "effects/effect.h"
#include "effects/velocity_difference.h"

namespace sph {
namespace {

class Xsph final : public Effect {
 public:
  Xsph(float inC, ParticleStore& ioStore) : m_c(inC), m_store(ioStore) {
    m_out[0] = ioStore.addColumn("xsph_vx", ColumnKind::Float, Persistence::Scratch);
    m_out[1] = ioStore.addColumn("xsph_vy", ColumnKind::Float, Persistence::Scratch);
    m_out[2] = ioStore.addColumn("xsph_vz", ColumnKind::Float, Persistence::Scratch);
  }
  const char* type() const override { return "xsph"; }
  EffectStage stage() const override { return EffectStage::Velocity; }

  EffectNeeds needs() const override { return {.neighbourVelocities = true}; }

  void apply(const EffectContext& inCtx) override {
    withKernel(inCtx.kernel, inCtx.h, [&](const auto& inKernel) { run<simd::FloatW>(inCtx, inKernel); });
  }

 private:
  template <class F, class K>
  void run(const EffectContext& inCtx, const K& inKernel) {
    const FluidView& v = inCtx.view;
    float* ox = m_store.floats(m_out[0]);
    float* oy = m_store.floats(m_out[1]);
    float* oz = m_store.floats(m_out[2]);
    const float c = m_c;
    sumVelocityDifferences<F>(
        inCtx, [&](auto inR) { return inKernel.w(inR); },
        [&](uint32_t inI, float inSx, float inSy, float inSz) {
          ox[inI] = v.vx[inI] + c * inSx;
          oy[inI] = v.vy[inI] + c * inSy;
          oz[inI] = v.vz[inI] + c * inSz;
        });
    inCtx.pool.parallelFor(v.n, kStreamBlock, [&](uint32_t, uint32_t inBegin, uint32_t inEnd, uint32_t) {
      for (uint32_t i = inBegin; i < inEnd; ++i) {
        v.vx[i] = ox[i];
        v.vy[i] = oy[i];
        v.vz[i] = oz[i];
      }
    });
  }
  float m_c;
  ParticleStore& m_store;
  ColumnId m_out[3];
};

}  // namespace

Result<std::unique_ptr<Effect>> makeXsph(const std::vector<float>& inValues, const EffectSetup& inSetup) {
  return std::unique_ptr<Effect>(std::make_unique<Xsph>(inValues.at(0), inSetup.store));
}

}  // namespace sph
