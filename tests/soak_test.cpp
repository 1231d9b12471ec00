// Soak: long runs of fluid that should come to rest and stay there. The tea at rest in the cup for a
// minute (the pour's settings) and the dam break run to rest for 30 s with both solvers: nothing lost or
// out of its vessel at any second, the kinetic energy falls to and stays below a small share of the
// fluid's potential energy, the density error stays bounded, and the heap does not grow. Slow-labelled:
// a minute of Release time; tools/test.sh runs them in its Release pass only.
#include <gtest/gtest.h>
#include <malloc.h>

#include <cmath>

#include "physics_checks.h"

namespace sph {
namespace {

std::size_t heapInUse() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
}

/// How many particles have left the teacup: beyond its outer wall (43 mm from its axis: 38 mm inside at
/// the rim, 3 mm of porcelain, a 2 mm margin) or above its 61 mm rim.
uint32_t outsideTheCup(const World& inW) {
  const ParticleStore& s = inW.particles();
  uint32_t outside = 0;
  for (uint32_t i = 0; i < s.size(); ++i) {
    const float x = s.floats(ParticleStore::kPosX)[i], y = s.floats(ParticleStore::kPosY)[i],
                z = s.floats(ParticleStore::kPosZ)[i];
    outside += (z > 0.061f || std::sqrt(x * x + y * y) > 0.043f) ? 1u : 0u;
  }
  return outside;
}

TEST(SoakSlow, TeaAtRestInTheCupForAMinute) {
  // The pour's fluid settings in the pour's cup: a 4 x 4 x 1.25 cm block of tea on its floor, low
  // enough that its first slump cannot climb the 4 cm of wall above it, then left alone.
  SceneDesc scene = test::teaInTheCup({-0.02f, -0.02f, 0.0075f}, {0.02f, 0.02f, 0.02f});
  scene.solver.densityTolerance = 0.005f;
  scene.solver.divergenceMaxIterations = 1;
  scene.solver.cfl = 0.4f;
  scene.colliders[0].friction = 0.05f;  // the cup as the pour places it
  scene.colliders[0].rotationDegrees = 90.0f;
  auto w = test::make(scene);
  ASSERT_TRUE(w);
  const uint32_t n = w->particles().size();
  ASSERT_EQ(outsideTheCup(*w), 0u);
  // The fluid's potential energy above the cup's floor: the scale its resting motion is measured against.
  const double potential = test::energyBudget(*w, 0.006f);
  std::size_t heapAt10 = 0;
  for (int second = 1; second <= 60; ++second) {
    const StepStatus st = w->advanceTo(second);
    ASSERT_EQ(st.flags & kNonFinite, 0u) << "at " << second << " s";
    ASSERT_EQ(w->particles().size(), n) << "at " << second << " s";
    ASSERT_EQ(outsideTheCup(*w), 0u) << "particles left the cup by " << second << " s";
    const FrameStats fs = w->stats();
    // Settled after a few seconds (the block starts at the lattice's rest density, a small jolt): from
    // then on its motion holds less than a ten-thousandth of the potential energy, and the density error
    // stays within twice the solver's tolerance.
    if (second >= 5) {
      EXPECT_LT(fs.kineticEnergy, 1e-4 * potential) << "at " << second << " s";
      EXPECT_LT(fs.meanDensityError, 2.0f * scene.solver.densityTolerance) << "at " << second << " s";
    }
    if (second == 10) heapAt10 = heapInUse();
  }
  // Memory is flat: the columns, grid and pair list were sized in the first seconds.
  EXPECT_LE(double(heapInUse()), 1.01 * double(heapAt10)) << "the heap grew between 10 s and 60 s";
}

class SoakDamBreakSlow : public ::testing::TestWithParam<SolverType> {};

TEST_P(SoakDamBreakSlow, RunsToRestFor30Seconds) {
  SceneDesc scene = test::damBreak(0.02f);
  scene.solver.type = GetParam();
  auto w = test::make(scene);
  ASSERT_TRUE(w);
  const uint32_t n = w->particles().size();
  const double budget = test::energyBudget(*w, 0.0f);
  double peak = 0.0;
  for (int second = 1; second <= 30; ++second) {
    const StepStatus st = w->advanceTo(second);
    ASSERT_EQ(st.flags & kNonFinite, 0u) << "at " << second << " s";
    test::expectSane(*w, n, budget);  // all kept, in the tank, out of the walls, no energy gained
    const double ke = w->stats().kineticEnergy;
    if (second <= 3) peak = std::max(peak, ke);
    // After the surge has spent itself the fluid stays at rest: below a thousandth of the energy it
    // was released with.
    if (second >= 20) {
      EXPECT_LT(ke, 1e-3 * budget) << "at " << second << " s";
    }
  }
  EXPECT_GT(peak, 0.05 * budget) << "the column must have collapsed for the test to mean anything";
}

INSTANTIATE_TEST_SUITE_P(Solvers, SoakDamBreakSlow, ::testing::Values(SolverType::Wcsph, SolverType::Dfsph),
                         [](const auto& inInfo) { return inInfo.param == SolverType::Wcsph ? "Wcsph" : "Dfsph"; });

}  // namespace
}  // namespace sph
