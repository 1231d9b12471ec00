// WCSPH physics and hard cases. Every case asserts: no NaN or infinity, particle count conserved, no
// particle inside a collider (closer than the particle radius s/2) or outside the tank, kinetic energy
// bounded by the potential energy available. Longer runs carry the "heavy" ctest label.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "effects/effect.h"
#include "passes/sph_passes.h"
#include "colliders/collider.h"
#include "core/parallel.h"
#include "emitters/emitter.h"
#include "grid/cell_grid.h"
#include "particles/particle_store.h"
#include "sph/world.h"
#include "physics_checks.h"

namespace sph {
namespace {

using test::damBreak;
using test::energyBudget;
using test::expectSane;
using test::make;

}  // namespace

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
  const std::vector<std::unique_ptr<Effect>> none;
  const EffectSetup setup{s, w->scene(), w->primitives(), w->supportRadius(), none};
  auto visc = createEffect({"viscosity", {{"nu", 0.01f}}}, setup, "test");
  ASSERT_TRUE(visc.ok());
  visc.value()->apply(EffectContext{w->pool(), v, KernelType::CubicSpline, w->supportRadius(), 0.0f, NeighbourSource{grid}, 0.0, w->primitives(), table});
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
