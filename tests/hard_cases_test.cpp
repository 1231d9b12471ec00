// The hard cases, run for both pressure solvers: each one must stay finite, keep every particle, keep
// every particle out of the solids and inside the tank, and never gain energy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "physics_checks.h"

namespace sph {
namespace {

using test::damBreak;
using test::energyBudget;
using test::expectSane;

class HardCase : public ::testing::TestWithParam<SolverType> {
 protected:
  /// The scene with this test's solver.
  SceneDesc with(SceneDesc inScene) const {
    inScene.solver.type = GetParam();
    return inScene;
  }
  std::unique_ptr<World> make(const SceneDesc& inScene, int inThreads = 2) const {
    return test::make(with(inScene), inThreads);
  }
};

TEST_P(HardCase, IsolatedParticleFallsWithExactlyG) {
  SceneDesc scene = test::blockScene({0, 0, 1}, {0.02f, 0.02f, 1.02f}, 0.02f);
  scene.solver.maxTimeStep = 1e-3f;
  auto w = make(scene);
  ASSERT_EQ(w->particles().size(), 1u);
  const float z0 = w->particles().floats(ParticleStore::kPosZ)[0];
  const int n = 200;
  for (int k = 0; k < n; ++k) w->step(1e-3f);
  const ParticleStore& s = w->particles();
  // Alone, its only neighbour is itself: pressure and viscosity vanish and a = g exactly.
  EXPECT_EQ(s.floats(ParticleStore::kAccZ)[0], -9.81f);
  EXPECT_EQ(s.floats(ParticleStore::kAccX)[0], 0.0f);
  EXPECT_NEAR(s.floats(ParticleStore::kVelZ)[0], -9.81f * n * 1e-3f, 1e-5f);
  // Symplectic Euler: z_n = z_0 - g dt^2 n (n + 1) / 2.
  EXPECT_NEAR(s.floats(ParticleStore::kPosZ)[0], z0 - 9.81f * 1e-6f * n * (n + 1) / 2.0f, 1e-4f);
  EXPECT_NEAR(w->time(), 0.2, 1e-6);
}


TEST_P(HardCase, TwoParticlesAtExactlyTheSamePosition) {
  SceneDesc scene = test::blockScene({0, 0, 0.1f}, {0.02f, 0.02f, 0.12f}, 0.02f);
  scene.colliders.push_back(test::openBox({-0.2f, -0.2f, 0}, {0.2f, 0.2f, 0.5f}, 0.04f));
  auto w = make(scene);
  ParticleStore& s = w->particles();
  const uint32_t j = s.append(1);
  for (uint16_t c = 0; c < s.columnCount(); ++c) s.uints(ColumnId{c})[j] = s.uints(ColumnId{c})[0];
  s.uints(ParticleStore::kId)[j] = 1;
  const double budget = energyBudget(*w, 0.0f);
  for (int k = 0; k < 400; ++k) w->step(1e-3f);
  expectSane(*w, 2, budget);
}


TEST_P(HardCase, BlockDroppedOntoASphereAndAPlaneInATank) {
  SceneDesc scene = test::blockScene({-0.1f, -0.1f, 0.4f}, {0.1f, 0.1f, 0.6f}, 0.02f);
  scene.colliders.push_back(test::openBox({-0.4f, -0.4f, 0}, {0.4f, 0.4f, 1.0f}, 0.04f));
  scene.colliders.push_back(test::ground(0.05f));  // a raised floor inside the tank
  ColliderDesc ball;
  ball.type = ColliderType::Sphere;
  ball.center = {0.03f, 0.0f, 0.2f};
  ball.radius = 0.1f;
  ball.restitution = 0.2f;
  scene.colliders.push_back(ball);
  scene.effects.push_back({"viscosity", {{"nu", 0.005f}}});
  auto w = make(scene);
  const uint32_t n = w->particles().size();
  const double budget = energyBudget(*w, 0.0f);
  for (int frame = 1; frame <= 20; ++frame) {
    const StepStatus st = w->advanceTo(frame * 0.05);
    EXPECT_EQ(st.flags & kNonFinite, 0u);
    expectSane(*w, n, budget);
  }
  // It has landed: nothing is still in free fall from 0.4 m.
  EXPECT_LT(w->stats().maxSpeed, std::sqrt(2.0 * 9.81 * 0.6));
}


TEST_P(HardCase, FarTooLargeRequestedStepIsCappedAndReported) {
  SceneDesc scene = damBreak(0.04f);
  scene.solver.maxTimeStep = 0.5f;
  auto w = make(scene);
  const uint32_t n = w->particles().size();
  const double budget = energyBudget(*w, 0.0f);
  const StepStatus st = w->step(1.0f);
  EXPECT_TRUE(st.flags & kDtCapped);
  EXPECT_LE(st.dt, st.stableDt);
  // At rest under gravity the force criterion (Monaghan 1992) bounds both solvers: 0.25 sqrt(h / g),
  // 23 ms here, against the 500 ms allowed and the 1 s asked.
  const float h = scene.fluid.spacing * scene.fluid.supportFactor;
  EXPECT_LE(st.dt, 0.25f * std::sqrt(h / 9.81f) * 1.0001f);
  StepStatus all = w->advanceTo(0.5);
  EXPECT_TRUE(all.flags & kDtCapped);
  expectSane(*w, n, budget);
}


TEST_P(HardCase, BothKernelsRunADamBreakWithoutNonFiniteValues) {
  for (KernelType kernel : {KernelType::CubicSpline, KernelType::WendlandC2}) {
    SceneDesc scene = damBreak(0.04f);
    scene.fluid.kernel = kernel;
    auto w = make(scene);
    const uint32_t n = w->particles().size();
    const double budget = energyBudget(*w, 0.0f);
    const StepStatus st = w->advanceTo(0.3);
    EXPECT_EQ(st.flags & kNonFinite, 0u) << "kernel " << int(kernel);
    expectSane(*w, n, budget);
    EXPECT_GT(w->stats().kineticEnergy, 0.0);
  }
}


TEST_P(HardCase, BothKernelsStartAPoolAtRestDensityAndKeepItStill) {
  for (KernelType kernel : {KernelType::CubicSpline, KernelType::WendlandC2}) {
    // A 12-layer pool filling an open box's floor; support 2 spacings, as the pour uses.
    const float s = 0.01f, side = 0.12f;
    SceneDesc scene = test::blockScene({0, 0, 0}, {side, side, side}, s);
    scene.colliders.push_back(test::openBox({0, 0, 0}, {side, side, 0.3f}, 2.0f * s));
    scene.effects.push_back({"viscosity", {{"nu", 0.005f}}});
    scene.solver.maxTimeStep = 2e-3f;
    scene.fluid.kernel = kernel;
    auto w = make(scene);
    const uint32_t n = w->particles().size();
    const float h = w->supportRadius();
    // The first step's density pass sees the lattice as built. Wendland C2's lattice sum at h = 2 s is
    // 1.034: with mass rho0 s^3 the whole pool started 3.4 % compressed, and DFSPH flung it out of the box.
    w->step(1.0f);
    const ParticleStore& st = w->particles();
    float interior = 0.0f, nearWalls = 0.0f;
    for (uint32_t i = 0; i < n; ++i) {
      const float x = st.floats(ParticleStore::kPosX)[i], y = st.floats(ParticleStore::kPosY)[i],
                  z = st.floats(ParticleStore::kPosZ)[i];
      if (z > side - h) continue;  // the free surface's reach
      const float dev = std::abs(st.floats(ParticleStore::kDensity)[i] / 1000.0f - 1.0f);
      const float wall = std::min({x, y, z, side - x, side - y});
      float& worst = wall > h ? interior : nearWalls;
      worst = std::max(worst, dev);
    }
    EXPECT_LT(interior, 2e-4f) << "kernel " << int(kernel) << ": interior density at rest";
    // At the walls the layered wall term is exact for one wall; edges and corners combine walls by the
    // product rule and sit up to 0.75 % over (cubic spline, measured).
    EXPECT_LT(nearWalls, 0.01f) << "kernel " << int(kernel) << ": density next to walls at rest";
    // Gravity then settles it: nothing may be set in motion faster than the settling itself.
    const double budget = energyBudget(*w, 0.0f);
    float fastest = 0.0f;
    for (int frame = 1; frame <= 10; ++frame) {
      w->advanceTo(frame * 0.05);
      fastest = std::max(fastest, w->stats().maxSpeed);
    }
    // DFSPH's top layers rearrange as in the still tank (Dfsph tests), a gain of 0.5 % (measured).
    expectSane(*w, n, budget, GetParam() == SolverType::Dfsph ? 0.01 : 1e-5);
    EXPECT_LT(fastest, 0.15f) << "kernel " << int(kernel) << ": a pool at rest must stay still";
  }
}


TEST_P(HardCase, OneAndTwoThreadsGiveTheSameState) {
  auto a = make(damBreak(0.04f), 1);
  auto b = make(damBreak(0.04f), 2);
  for (int k = 0; k < 150; ++k) {
    a->step(1.0f);
    b->step(1.0f);
  }
  EXPECT_EQ(a->stateHash(), b->stateHash());
  EXPECT_EQ(a->time(), b->time());
}


TEST_P(HardCase, TwoWorldsCoexistInOneProcess) {
  auto a = make(damBreak(0.04f), 1);
  auto b = make(damBreak(0.05f), 2);
  a->step(1.0f);
  b->step(1.0f);
  EXPECT_NE(a->particles().size(), b->particles().size());
  EXPECT_NE(a->supportRadius(), b->supportRadius());
}

// Fluid placed inside a solid is refused with the block, the collider and the fix, not flung out.
TEST_P(HardCase, FluidInsideASolidIsRefused) {
  SceneDesc scene = test::blockScene({-0.05f, -0.05f, -0.05f}, {0.05f, 0.05f, 0.05f}, 0.02f);
  ColliderDesc ball;
  ball.type = ColliderType::Sphere;
  ball.center = {0, 0, 0};
  ball.radius = 0.03f;
  scene.colliders.push_back(ball);
  auto created = World::create(with(scene), 1);
  ASSERT_FALSE(created.ok());
  // The 5^3 lattice at 0, +-2, +-4 cm: inside the 3 cm ball are the centre, its 6 face neighbours and the
  // 12 at (+-2, +-2, 0) cm and permutations (|x|^2 = 8 < 9 cm^2), 19 in all.
  EXPECT_NE(created.message().find("/blocks/0: 19 of its 125 particles start inside /colliders/0; move or shrink the block"),
            std::string::npos)
      << created.message();
  scene.blocks[0].clearOfWalls = true;
  EXPECT_TRUE(World::create(with(scene), 1).ok());
}

// A block that overlaps an earlier one would start at twice the rest density there: refused, with both
// named; blocks that only touch are accepted.
TEST_P(HardCase, OverlappingBlocksAreRefused) {
  SceneDesc scene = test::blockScene({0, 0, 0}, {0.2f, 0.2f, 0.2f}, 0.02f);
  BlockDesc inner = scene.blocks[0];
  inner.min = {0.1f, 0.0f, 0.0f};
  inner.max = {0.3f, 0.2f, 0.2f};
  scene.blocks.push_back(inner);
  scene.colliders.push_back(test::openBox({0, 0, 0}, {0.4f, 0.2f, 0.6f}, 0.04f));
  auto created = World::create(with(scene), 1);
  ASSERT_FALSE(created.ok());
  // The second block's lattice columns at x = 11, 13, ..., 19 cm lie inside the first: 5 x 10 x 10.
  EXPECT_NE(created.message().find("/blocks/1: 500 of its 1000 particles start inside /blocks/0"), std::string::npos)
      << created.message();
  scene.blocks[1].min.x = 0.2f;
  scene.blocks[1].max.x = 0.4f;
  EXPECT_TRUE(World::create(with(scene), 1).ok());
}

// An emitter whose disc lies wholly inside a solid would never emit: refused, not run without fluid.
TEST_P(HardCase, AnEmitterInsideASolidIsRefused) {
  SceneDesc scene = test::blockScene({0.5f, 0.5f, 0.5f}, {0.52f, 0.52f, 0.52f}, 0.02f);
  ColliderDesc ball;
  ball.type = ColliderType::Sphere;
  ball.center = {0, 0, 0};
  ball.radius = 0.1f;
  scene.colliders.push_back(ball);
  EmitterDesc e;
  e.position = {0, 0, 0.02f};
  e.radius = 0.03f;
  e.rate = 1e-5f;
  e.volume = 1e-5f;
  scene.emitters.push_back(e);
  auto created = World::create(with(scene), 1);
  ASSERT_FALSE(created.ok());
  EXPECT_NE(created.message().find("/emitters/0: all "), std::string::npos) << created.message();
  EXPECT_NE(created.message().find("lie within s/2 of a solid at t = 0"), std::string::npos) << created.message();
  // Above the ball it emits.
  scene.emitters[0].position = {0, 0, 0.3f};
  EXPECT_TRUE(World::create(with(scene), 1).ok());
}

// A minimum step above the stable one is held, and reported as such by both solvers.
TEST_P(HardCase, AMinimumStepAboveTheStableOneIsReported) {
  SceneDesc scene = damBreak(0.02f);
  scene.solver.minTimeStep = 0.02f;
  scene.solver.maxTimeStep = 0.05f;
  auto w = make(scene);
  const StepStatus s = w->step(0.05f);
  EXPECT_TRUE(s.flags & kDtBelowMinimum) << "stable " << s.stableDt << " s, taken " << s.dt << " s";
  EXPECT_LT(s.stableDt, 0.02f);
  EXPECT_GE(s.dt, 0.02f);
}

INSTANTIATE_TEST_SUITE_P(Solvers, HardCase, ::testing::Values(SolverType::Wcsph, SolverType::Dfsph),
                         [](const auto& inInfo) { return inInfo.param == SolverType::Wcsph ? "Wcsph" : "Dfsph"; });

/// The hard cases that take seconds in Release: run there only (the "slow" label).
class HardCaseSlow : public HardCase {};

// The dam break at water's viscosity (10^-6 against the hard cases' 5 10^-3): nothing damps the run-up
// jet, which climbs the far wall to about 1.5 m from the 0.4 m column (measured 1.61 m with WCSPH, 1.54 m
// with DFSPH), so the tank is 2 m tall; in a 1.2 m one a drop goes over its top and falls forever. For
// 3 s every particle stays in the tank and out of its walls, and the mechanical energy never grows. Slow:
// 8 s in Release, four and a half minutes under ASan + UBSan.
TEST_P(HardCaseSlow, DamBreakAtWatersViscosityKeepsItsTeaAndGainsNoEnergy) {
  SceneDesc scene = damBreak(0.02f);
  scene.colliders[0] = test::openBox({0, 0, 0}, {0.8f, 0.2f, 2.0f}, 0.04f);
  scene.effects[0].params = {{"nu", 1e-6f}};
  auto w = make(scene);
  const uint32_t n = w->particles().size();
  const double budget = energyBudget(*w, 0.0f);
  double highest = 0;
  for (int frame = 1; frame <= 30; ++frame) {
    w->advanceTo(frame * 0.1);
    expectSane(*w, n, budget);
    for (uint32_t i = 0; i < n; ++i) highest = std::max<double>(highest, w->particles().floats(ParticleStore::kPosZ)[i]);
  }
  EXPECT_GT(highest, 1.2) << "the run-up should climb far above the column at this viscosity";
}

INSTANTIATE_TEST_SUITE_P(Solvers, HardCaseSlow, ::testing::Values(SolverType::Wcsph, SolverType::Dfsph),
                         [](const auto& inInfo) { return inInfo.param == SolverType::Wcsph ? "Wcsph" : "Dfsph"; });

}  // namespace
}  // namespace sph
