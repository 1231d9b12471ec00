// Effects: a scene pays nothing for an effect it does not list (no object, no column, no time), effects
// run in the scene's order, and each does its physics: viscosity damps relative motion, XSPH smooths
// velocities toward the neighbourhood mean, both without creating momentum.
#include "effects/effect.h"

#include <gtest/gtest.h>

#include <random>

#include "colliders/collider.h"
#include "core/parallel.h"
#include "emitters/emitter.h"
#include "grid/cell_grid.h"
#include "particles/particle_store.h"
#include "sph/world.h"
#include "test_scenes.h"

namespace sph {
namespace {

std::unique_ptr<World> randomBlob(std::vector<EffectDesc> inEffects) {
  SceneDesc s = test::blockScene({0, 0, 0}, {0.2f, 0.2f, 0.2f}, 0.02f);
  s.gravity = {0, 0, 0};
  s.solver.speedOfSound = 5.0f;
  s.effects = std::move(inEffects);
  auto w = World::create(s, 2);
  EXPECT_TRUE(w.ok()) << w.message();
  ParticleStore& p = w.value()->particles();
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-0.2f, 0.2f);
  for (uint32_t i = 0; i < p.size(); ++i) {
    p.floats(ParticleStore::kVelX)[i] = u(rng);
    p.floats(ParticleStore::kVelY)[i] = u(rng);
    p.floats(ParticleStore::kVelZ)[i] = u(rng);
  }
  return std::move(w.value());
}

double velocityVariance(const World& inW) {
  const ParticleStore& p = inW.particles();
  double sum = 0;
  for (uint32_t i = 0; i < p.size(); ++i) {
    const float vx = p.floats(ParticleStore::kVelX)[i], vy = p.floats(ParticleStore::kVelY)[i],
                vz = p.floats(ParticleStore::kVelZ)[i];
    sum += vx * vx + vy * vy + vz * vz;
  }
  return sum / p.size();
}

}  // namespace

TEST(Effects, UnlistedEffectsAllocateNothing) {
  auto none = randomBlob({});
  auto xsph = randomBlob({{"xsph", {}}});
  EXPECT_TRUE(none->effects().empty());
  EXPECT_FALSE(none->particles().findColumn("xsph_vx").has_value());
  ASSERT_EQ(xsph->effects().size(), 1u);
  EXPECT_TRUE(xsph->particles().findColumn("xsph_vx").has_value());
  EXPECT_EQ(xsph->particles().columnCount(), none->particles().columnCount() + 3);
  EXPECT_LT(none->particles().bytes(), xsph->particles().bytes());
}

TEST(Effects, RunInTheSceneOrderWithDefaults) {
  auto w = randomBlob({{"xsph", {}}, {"viscosity", {{"nu", 0.01f}}}});
  ASSERT_EQ(w->effects().size(), 2u);
  EXPECT_STREQ(w->effects()[0]->type(), "xsph");
  EXPECT_STREQ(w->effects()[1]->type(), "viscosity");
  EXPECT_NEAR(w->effects()[1]->maxTimeStep(0.04f), 0.125f * 0.04f * 0.04f / 0.01f, 1e-6f);
}

TEST(Effects, ViscosityAndXsphDampRelativeMotion) {
  auto plain = randomBlob({});
  auto visc = randomBlob({{"viscosity", {{"nu", 0.05f}}}});
  auto xsph = randomBlob({{"xsph", {{"c", 0.5f}}}});
  for (int k = 0; k < 20; ++k) {
    plain->step(5e-4f);
    visc->step(5e-4f);
    xsph->step(5e-4f);
  }
  const double v0 = velocityVariance(*plain);
  EXPECT_LT(velocityVariance(*visc), 0.8 * v0);
  EXPECT_LT(velocityVariance(*xsph), 0.8 * v0);
}

TEST(Effects, RegistryListsEveryEffectWithParameterTables) {
  ASSERT_GE(effectRegistry().size(), 2u);
  for (const EffectInfo& e : effectRegistry()) {
    EXPECT_NE(findEffect(e.type), nullptr);
    for (const EffectParam& p : e.params) {
      EXPECT_LE(p.minValue, p.defaultValue);
      EXPECT_GE(p.maxValue, p.defaultValue);
    }
  }
  EXPECT_EQ(findEffect("none_such"), nullptr);
}

}  // namespace sph
