// WCSPH physics and hard cases. Every case asserts: no NaN or infinity, particle count conserved, no
// particle inside a collider (closer than the particle radius s/2) or outside the tank, kinetic energy
// bounded by the potential energy available. Longer runs carry the "heavy" ctest label.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "effects/effect.h"
#include "passes/sph_passes.h"
#include "sph/world.h"
#include "test_scenes.h"

namespace sph {
namespace {

std::unique_ptr<World> make(const SceneDesc& inScene, int inThreads = 2) {
  auto w = World::create(inScene, inThreads);
  EXPECT_TRUE(w.ok()) << w.message();
  return w.ok() ? std::move(w.value()) : nullptr;
}

/// The invariants every hard case must keep.
void expectSane(const World& inW, uint32_t inCount, double inMaxKinetic) {
  const ParticleStore& s = inW.particles();
  ASSERT_EQ(s.size(), inCount) << "particles were lost or created";
  const float r = 0.5f * inW.scene().fluid.spacing;
  for (uint32_t i = 0; i < s.size(); ++i) {
    const float x = s.floats(ParticleStore::kPosX)[i], y = s.floats(ParticleStore::kPosY)[i],
                z = s.floats(ParticleStore::kPosZ)[i];
    ASSERT_TRUE(std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) << "particle " << i;
    ASSERT_TRUE(std::isfinite(s.floats(ParticleStore::kVelX)[i]) && std::isfinite(s.floats(ParticleStore::kVelZ)[i]));
    for (const Primitive& p : inW.primitives()) {
      Vec3 n;
      ASSERT_GE(p.distance(x, y, z, n), r * (1.0f - 1e-3f)) << "particle " << i << " inside a collider at (" << x
                                                            << ", " << y << ", " << z << ")";
      if (p.kind == Primitive::Kind::OpenBox) {
        ASSERT_TRUE(x > p.a.x && x < p.b.x && y > p.a.y && y < p.b.y && z > p.a.z) << "particle " << i << " left the tank";
      }
    }
  }
  EXPECT_LE(inW.stats().kineticEnergy, inMaxKinetic);
}

/// Potential energy available to a scene: total mass x g x (fluid top - tank floor), plus initial KE.
double energyBudget(const World& inW, float inFloorZ) {
  double e = 0;
  const ParticleStore& s = inW.particles();
  const float g = length(inW.scene().gravity);
  for (uint32_t i = 0; i < s.size(); ++i) {
    const float* v[] = {s.floats(ParticleStore::kVelX), s.floats(ParticleStore::kVelY), s.floats(ParticleStore::kVelZ)};
    const float m = s.floats(ParticleStore::kMass)[i];
    e += m * g * (s.floats(ParticleStore::kPosZ)[i] - inFloorZ) + 0.5 * m * (v[0][i] * v[0][i] + v[1][i] * v[1][i] + v[2][i] * v[2][i]);
  }
  return e;
}

SceneDesc damBreak(float inSpacing) {
  SceneDesc s = test::blockScene({0, 0, 0}, {0.2f, 0.2f, 0.4f}, inSpacing);
  s.colliders.push_back(test::openBox({0, 0, 0}, {0.8f, 0.2f, 1.2f}, 2.0f * inSpacing));
  s.effects.push_back({"viscosity", {{"nu", 0.005f}}});
  return s;
}

}  // namespace

TEST(Wcsph, IsolatedParticleFallsWithExactlyG) {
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

TEST(Wcsph, TwoParticlesAtExactlyTheSamePosition) {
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

TEST(Wcsph, BlockDroppedOntoASphereAndAPlaneInATank) {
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

TEST(Wcsph, FarTooLargeRequestedStepIsCappedAndReported) {
  SceneDesc scene = damBreak(0.04f);
  scene.solver.maxTimeStep = 0.5f;
  auto w = make(scene);
  const uint32_t n = w->particles().size();
  const double budget = energyBudget(*w, 0.0f);
  const StepStatus st = w->step(1.0f);
  EXPECT_TRUE(st.flags & kDtCapped);
  EXPECT_LE(st.dt, st.stableDt);
  EXPECT_LT(st.dt, 0.01f);
  StepStatus all = w->advanceTo(0.5);
  EXPECT_TRUE(all.flags & kDtCapped);
  expectSane(*w, n, budget);
}

TEST(Wcsph, BothKernelsRunADamBreakWithoutNonFiniteValues) {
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

TEST(Wcsph, MomentumIsConservedWithoutGravityOrColliders) {
  SceneDesc scene = test::blockScene({0, 0, 0}, {0.2f, 0.2f, 0.2f}, 0.02f);
  scene.gravity = {0, 0, 0};
  scene.solver.speedOfSound = 10.0f;
  auto w = make(scene);
  ParticleStore& s = w->particles();
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  for (uint32_t i = 0; i < s.size(); ++i) {
    s.floats(ParticleStore::kVelX)[i] = u(rng);
    s.floats(ParticleStore::kVelY)[i] = u(rng);
    s.floats(ParticleStore::kVelZ)[i] = u(rng);
  }
  auto momentum = [&] {
    double p[3] = {0, 0, 0};
    for (uint32_t i = 0; i < s.size(); ++i) {
      const double m = s.floats(ParticleStore::kMass)[i];
      p[0] += m * s.floats(ParticleStore::kVelX)[i];
      p[1] += m * s.floats(ParticleStore::kVelY)[i];
      p[2] += m * s.floats(ParticleStore::kVelZ)[i];
    }
    return std::vector<double>{p[0], p[1], p[2]};
  };
  const auto before = momentum();
  for (int k = 0; k < 100; ++k) w->step(1e-3f);
  const auto after = momentum();
  // Total |p| of the random field is ~ sqrt(N) m 0.3; the symmetric pressure force keeps the sum to rounding.
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(after[c], before[c], 1e-4) << "axis " << c;
}

TEST(Wcsph, OneAndTwoThreadsGiveTheSameState) {
  auto a = make(damBreak(0.04f), 1);
  auto b = make(damBreak(0.04f), 2);
  for (int k = 0; k < 150; ++k) {
    a->step(1.0f);
    b->step(1.0f);
  }
  EXPECT_EQ(a->stateHash(), b->stateHash());
  EXPECT_EQ(a->time(), b->time());
}

TEST(Wcsph, TwoWorldsCoexistInOneProcess) {
  auto a = make(damBreak(0.04f), 1);
  auto b = make(damBreak(0.05f), 2);
  a->step(1.0f);
  b->step(1.0f);
  EXPECT_NE(a->particles().size(), b->particles().size());
  EXPECT_NE(a->supportRadius(), b->supportRadius());
}

TEST(Wcsph, DensityAndForcePassesAtWidthWEqualWidth1) {
  SceneDesc scene = damBreak(0.03f);
  auto w = make(scene);
  w->advanceTo(0.1);  // a moving, irregular state
  w->step(1.0f);      // sorted grid matches the positions
  ParticleStore& s = w->particles();
  const ColumnId pr = *s.findColumn("p_over_rho2"), vol = *s.findColumn("volume"), gx = *s.findColumn("wall_grad_x"), gy = *s.findColumn("wall_grad_y"),
                 gz = *s.findColumn("wall_grad_z");
  // Re-sort so the grid indexes the current order, then run each pass at both widths.
  CellGrid grid;
  grid.setRadius(w->supportRadius());
  grid.rebuild(w->pool(), s.floats(ParticleStore::kPosX), s.floats(ParticleStore::kPosY), s.floats(ParticleStore::kPosZ), s.size());
  s.permute(w->pool(), grid.permutation());
  const FluidView v = makeFluidView(s, pr, vol, gx, gy, gz);
  const WallKernelTable table(KernelType::CubicSpline, w->supportRadius(), scene.fluid.spacing);
  const WallSet walls{&w->primitives(), &table, 1000.0f, w->supportRadius()};
  const CubicSpline k(w->supportRadius());
  computeDensity<simd::Float1>(w->pool(), grid, k, walls, v);
  const std::vector<float> rho1(v.rho, v.rho + v.n);
  computeDensity<simd::FloatW>(w->pool(), grid, k, walls, v);
  computePressureTait(w->pool(), v, 1000.0f, 1e5f, 7);
  computePressureAcc<simd::Float1>(w->pool(), grid, k, walls, scene.gravity, 0.01f, v);
  const std::vector<float> az1(v.az, v.az + v.n);
  computePressureAcc<simd::FloatW>(w->pool(), grid, k, walls, scene.gravity, 0.01f, v);
  float maxAz = 0;
  for (uint32_t i = 0; i < v.n; ++i) maxAz = std::max(maxAz, std::abs(az1[i]));
  for (uint32_t i = 0; i < v.n; ++i) {
    ASSERT_NEAR(v.rho[i], rho1[i], 1e-4f * rho1[i]) << i;
    ASSERT_NEAR(v.az[i], az1[i], 1e-4f * maxAz) << i;
  }
  // The viscosity fused into the force pass equals the stand-alone effect pass.
  const std::vector<float> azFused(v.az, v.az + v.n), axFused(v.ax, v.ax + v.n);
  computePressureAcc<simd::FloatW>(w->pool(), grid, k, walls, scene.gravity, 0.0f, v);
  auto visc = createEffect({"viscosity", {{"nu", 0.01f}}}, s, "test");
  ASSERT_TRUE(visc.ok());
  visc.value()->apply(EffectContext{w->pool(), grid, v, KernelType::CubicSpline, w->supportRadius(), 0.0f});
  for (uint32_t i = 0; i < v.n; ++i) {
    ASSERT_NEAR(v.az[i], azFused[i], 1e-4f * maxAz) << i;
    ASSERT_NEAR(v.ax[i], axFused[i], 1e-4f * maxAz) << i;
  }
}

// ---- heavy ----

TEST(WcsphHeavy, DamBreakRunsToRest) {
  auto w = make(damBreak(0.025f));
  const uint32_t n = w->particles().size();
  const double budget = energyBudget(*w, 0.0f);
  double peak = 0;
  for (int frame = 1; frame <= 40; ++frame) {
    w->advanceTo(frame * 0.1);
    expectSane(*w, n, budget);
    peak = std::max(peak, w->stats().kineticEnergy);
  }
  EXPECT_GT(peak, 0.05 * budget) << "the column never collapsed";
  EXPECT_LT(w->stats().kineticEnergy, 0.02 * peak) << "still sloshing after 4 s";
  EXPECT_LT(w->stats().meanDensityError, 0.01f);
}

TEST(WcsphHeavy, StillTankSettlesToHydrostaticPressure) {
  SceneDesc scene = test::blockScene({0, 0, 0}, {0.3f, 0.3f, 0.3f}, 0.02f);
  scene.colliders.push_back(test::openBox({0, 0, 0}, {0.3f, 0.3f, 0.6f}, 0.04f));
  scene.effects.push_back({"viscosity", {{"nu", 0.005f}}});
  auto w = make(scene);
  const uint32_t n = w->particles().size();
  const double budget = energyBudget(*w, 0.0f);
  float earlySpeed = 0;
  for (int frame = 1; frame <= 30; ++frame) {
    w->advanceTo(frame * 0.1);
    expectSane(*w, n, budget);
    if (frame == 3) earlySpeed = w->stats().maxSpeed;
  }
  EXPECT_LT(w->stats().maxSpeed, 0.5f * earlySpeed) << "velocities did not decay";
  EXPECT_LT(w->stats().meanDensityError, 0.01f) << "WCSPH tank should stay within 1 % compression";
  // Pressure at depth against rho g (H - z), averaged over interior particles in slabs away from walls.
  const ParticleStore& s = w->particles();
  float top = 0;
  for (uint32_t i = 0; i < n; ++i) top = std::max(top, s.floats(ParticleStore::kPosZ)[i]);
  double num = 0, den = 0;
  for (uint32_t i = 0; i < n; ++i) {
    const float x = s.floats(ParticleStore::kPosX)[i], y = s.floats(ParticleStore::kPosY)[i], z = s.floats(ParticleStore::kPosZ)[i];
    if (x < 0.08f || x > 0.22f || y < 0.08f || y > 0.22f || z > top - 0.08f) continue;
    num += s.floats(ParticleStore::kPressure)[i];
    den += 1000.0 * 9.81 * (top + 0.01 - z);  // the surface lies half a spacing above the top particle
  }
  ASSERT_GT(den, 0);
  EXPECT_NEAR(num / den, 1.0, 0.15) << "mean pressure / rho g h";
}

}  // namespace sph
