// The teapot effect (scenes/teapot_effect.json; Duez et al. 2010, "Wetting controls separation of
// inertial flows from solid surfaces", PRL 104): tea fed from upstream in the spout's channel reaches the
// lip through the spout; at a trickle a wetting spout turns it round the lip and down its underside, at a
// full pour the stream leaves the lip cleanly, and a non-wetting spout sheds it at every flow.
//
// The measure follows every particle by id in the pot's own frame (the mesh's, in metres): it has left
// the spout once it rises above the opening's plane (z = 95.4 mm, x 86-98 mm, the only way out of the
// channel). It has left the lip free of the spout once it is 5 mm in front of the lip's outermost point
// (x = 110 mm: the stream, whose fast part goes forward in this frame before it falls), or else once it
// is 5.4 mm below the opening's plane: behind x = 100 mm it is then on the spout's outer underside (which
// runs from the lip, x = 101-105 mm, back down to the body), in front of it falling free (gravity in
// the tilted pot's frame points forward, so even a drop let go right at the lip falls in front). Each
// particle counts once, so the share of counted particles in a time window is the share of the flow by
// volume.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "colliders/collider.h"
#include "io/scene_loader.h"
#include "physics_checks.h"

namespace sph {
namespace {

constexpr float kOpeningZ = 0.0954f;   // the opening's plane in the pot's frame [m]
constexpr float kOutAboveZ = kOpeningZ + 0.0006f;
constexpr float kLeftBelowZ = kOpeningZ - 0.0054f;
constexpr float kUndersideX = 0.100f;  // behind this, below the lip: the spout's outer underside
constexpr float kFreeX = 0.110f;       // 5 mm in front of the lip's outermost point
constexpr float kOpeningMinX = 0.075f; // everything above the plane beyond this left through the opening

/// How the particles leave the spout, counted per time window.
class SpoutMeter {
 public:
  SpoutMeter(std::size_t inPot) : m_pot(inPot) {}

  /// Advances each particle's state; call after every step.
  void update(const World& inWorld) {
    const ParticleStore& s = inWorld.particles();
    const Primitive& pot = inWorld.primitives()[m_pot];
    const float* x = s.floats(ParticleStore::kPosX);
    const float* y = s.floats(ParticleStore::kPosY);
    const float* z = s.floats(ParticleStore::kPosZ);
    const uint32_t* id = s.uints(ParticleStore::kId);
    for (uint32_t i = 0; i < s.size(); ++i) {
      if (id[i] >= m_state.size()) m_state.resize(id[i] + 1, State::InSpout);
      State& k = m_state[id[i]];
      if (k == State::Underside || k == State::Free) continue;
      const Vec3 l = pot.toLocal(x[i], y[i], z[i]);
      if (k == State::InSpout && l.z > kOutAboveZ && l.x > kOpeningMinX) k = State::Out;
      if (k == State::Out && (l.z < kLeftBelowZ || l.x > kFreeX)) {
        k = l.x < kUndersideX ? State::Underside : State::Free;
        ++(k == State::Underside ? m_underside : m_free);
      }
    }
  }
  /// Counts since the last call.
  struct Window {
    uint64_t underside = 0, free = 0;
    uint64_t total() const { return underside + free; }
    double share() const { return total() > 0 ? double(underside) / double(total()) : 0.0; }
  };
  Window take() {
    const Window w{m_underside - m_taken.underside, m_free - m_taken.free};
    m_taken = {m_underside, m_free};
    return w;
  }
  /// Particles still in the spout's channel (never out).
  uint32_t inSpout(const World& inWorld) const {
    const ParticleStore& s = inWorld.particles();
    const uint32_t* id = s.uints(ParticleStore::kId);
    uint32_t n = 0;
    for (uint32_t i = 0; i < s.size(); ++i) n += m_state[id[i]] == State::InSpout ? 1u : 0u;
    return n;
  }

 private:
  enum class State : uint8_t { InSpout, Out, Underside, Free };
  std::size_t m_pot;
  std::vector<State> m_state;
  uint64_t m_underside = 0, m_free = 0;
  Window m_taken;
};

/// Runs the scene to inEnd, stepping the meter, and returns the windows [0.25 k, 0.25 (k + 1)).
std::vector<SpoutMeter::Window> pour(const SceneDesc& inScene, double inEnd) {
  auto w = test::make(inScene);
  EXPECT_TRUE(w);
  if (!w) return {};
  const std::size_t pot = 2;
  EXPECT_NE(inScene.colliders[pot].file.find("teapot"), std::string::npos) << "collider 2 must be the pot";
  SpoutMeter meter(pot);
  std::vector<SpoutMeter::Window> windows;
  for (int k = 1; k * 0.25 <= inEnd + 1e-9; ++k) {
    while (w->time() < k * 0.25 - 1e-9) {
      const StepStatus st = w->step(static_cast<float>(k * 0.25 - w->time()));
      EXPECT_EQ(st.flags & kNonFinite, 0u);
      if (st.flags & kNonFinite) return windows;
      meter.update(*w);
    }
    EXPECT_EQ(uint64_t(w->particles().size()), w->stats().emitted) << "particles lost at " << w->time() << " s";
    windows.push_back(meter.take());
    std::printf("  t %.2f s  angle %.1f  particles %u  in the spout %u  underside %llu  free %llu  share %.3f\n",
                w->time(), w->angle(pot), w->particles().size(), meter.inSpout(*w),
                static_cast<unsigned long long>(windows.back().underside),
                static_cast<unsigned long long>(windows.back().free), windows.back().share());
  }
  return windows;
}

SpoutMeter::Window sum(const std::vector<SpoutMeter::Window>& inW, double inFrom, double inTo) {
  SpoutMeter::Window s;
  for (std::size_t k = 0; k < inW.size(); ++k)
    if (k * 0.25 >= inFrom - 1e-9 && (k + 1) * 0.25 <= inTo + 1e-9) {
      s.underside += inW[k].underside;
      s.free += inW[k].free;
    }
  return s;
}

SceneDesc teapotEffectScene() {
  auto scene = loadScene(SPH_SCENES_DIR "/teapot_effect.json");
  EXPECT_TRUE(scene.ok()) << scene.message();
  return scene.ok() ? scene.value() : SceneDesc{};
}

// The wetting spout: the scene as shipped (glazed porcelain, adhesion 2.5). Its flow rises from nothing at
// 35 deg (1.5 s) to 20 ml/s at 55 deg (6 s). Measured: 77 % of the flow on the underside over 1.75-2.25 s
// (2-3 ml/s), falling through 41 % (4.4 ml/s) and 17 % (14 ml/s) to 0.3 % over 5.5-6 s (16-19 ml/s).
TEST(TeapotEffectSlow, ATrickleRunsDownTheUndersideAndAFullPourLeavesCleanly) {
  const SceneDesc scene = teapotEffectScene();
  ASSERT_EQ(scene.colliders.size(), 3u);
  ASSERT_GT(scene.colliders[2].adhesion, 1.0f) << "the scene's spout must wet";
  const auto w = pour(scene, 6.5);
  ASSERT_EQ(w.size(), 26u);
  const SpoutMeter::Window trickle = sum(w, 2.0, 3.0), full = sum(w, 6.0, 6.5);
  EXPECT_GT(trickle.total(), 100u) << "the trickle must have begun by 2.25 s";
  EXPECT_GT(trickle.share(), 0.5) << trickle.underside << " of " << trickle.total() << " down the underside";
  EXPECT_GT(full.total(), 4000u) << "the full pour";
  EXPECT_LT(full.share(), 0.05) << full.underside << " of " << full.total() << " down the underside";
}

// A non-wetting spout (adhesion 0 on the pot; the cup still wets): the same flows all leave the lip. Measured:
// no particle of any window on the underside.
TEST(TeapotEffectSlow, ANonWettingSpoutShedsEveryFlow) {
  SceneDesc scene = teapotEffectScene();
  ASSERT_EQ(scene.colliders.size(), 3u);
  scene.colliders[2].adhesion = 0.0f;
  const auto w = pour(scene, 6.5);
  ASSERT_EQ(w.size(), 26u);
  uint64_t counted = 0;
  for (std::size_t k = 0; k < w.size(); ++k) {
    counted += w[k].total();
    if (w[k].total() >= 50) {
      EXPECT_LT(w[k].share(), 0.02) << "window " << k * 0.25 << " s";
    }
  }
  EXPECT_GT(counted, 20000u) << "the pour must have run";
  EXPECT_LT(sum(w, 0.0, 6.5).share(), 0.01);
}

}  // namespace
}  // namespace sph
