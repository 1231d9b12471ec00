// The viscosity effect's nu, measured, and its walls: a Taylor-Green vortex in a free-slip box (weightless, frictionless
// walls) is an exact Navier-Stokes solution, u = U sin(kx) cos(kz), w = -U cos(kx) sin(kz) with
// k = pi / L, whose amplitude decays as exp(-2 nu k^2 t). The walls are free-slip for the viscosity too
// (its sum has no wall term), as the solution's are. The amplitude is the velocity field projected onto
// the mode, so the other modes the particles' noise adds do not enter. With `walls` 1 a plate is
// no-slip: a layer sliding over it slows as Stokes' first problem says.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "particles/particle_store.h"
#include "physics_checks.h"

namespace sph {
namespace {

/// The effective viscosity over the set one, from the amplitude's decay.
struct Decay {
  double early, late;  ///< nu_eff / nu over the first 0.1 s and over 0.5 s
};

Decay taylorGreen(SolverType inSolver, float inSpacing, float inNu) {
  const float l = 0.1f, depth = 0.02f, u = 0.01f, k = 3.14159265f / l;
  SceneDesc scene = test::blockScene({0, 0, 0}, {l, depth, l}, inSpacing);
  scene.gravity = {0, 0, 0};
  ColliderDesc box = test::openBox({0, 0, 0}, {l, depth, 2.0f * l}, 2.0f * inSpacing);
  box.friction = 0.0f;
  scene.colliders.push_back(box);
  scene.effects.push_back({"viscosity", {{"nu", inNu}}});
  scene.solver.type = inSolver;
  scene.solver.maxTimeStep = 0.002f;
  auto w = test::make(scene);
  EXPECT_TRUE(w);
  if (!w) return {};
  ParticleStore& p = w->particles();
  const auto mode = [&](uint32_t inI, double& outX, double& outZ) {
    const float x = p.floats(ParticleStore::kPosX)[inI], z = p.floats(ParticleStore::kPosZ)[inI];
    outX = std::sin(k * x) * std::cos(k * z);
    outZ = -std::cos(k * x) * std::sin(k * z);
  };
  for (uint32_t i = 0; i < p.size(); ++i) {
    double mx, mz;
    mode(i, mx, mz);
    p.floats(ParticleStore::kVelX)[i] = static_cast<float>(u * mx);
    p.floats(ParticleStore::kVelZ)[i] = static_cast<float>(u * mz);
  }
  const auto amplitude = [&] {
    double num = 0.0, den = 0.0;
    for (uint32_t i = 0; i < p.size(); ++i) {
      double mx, mz;
      mode(i, mx, mz);
      num += p.floats(ParticleStore::kVelX)[i] * mx + p.floats(ParticleStore::kVelZ)[i] * mz;
      den += mx * mx + mz * mz;
    }
    return num / den / u;
  };
  const double energy = test::energyBudget(*w, 0.0f);  // weightless: the vortex's kinetic energy
  const double rate = 2.0 * inNu * k * k;
  w->advanceTo(0.1);
  const double early = -std::log(amplitude()) / (rate * 0.1);
  w->advanceTo(0.5);
  const double late = -std::log(amplitude()) / (rate * 0.5);
  // Kept, finite, out of the walls. WCSPH only loses energy; DFSPH's weightless free surface jitters and
  // its kinetic energy ends 2.7 times the vortex's (measured; the projection above leaves that noise out).
  test::expectSane(*w, p.size(), energy, inSolver == SolverType::Dfsph ? 3.0 : 1e-5);
  return {early, late};
}

// Measured, nu 1e-3 m^2/s at 5 mm: DFSPH 1.09 over the first 0.1 s and 0.84 over 0.5 s, WCSPH 0.86 and
// 0.79 (DFSPH at 2.5 and 1.25 mm: 0.84-0.86 over 0.5 s). The decay slows as the flow stirs the lattice
// into disorder, over which the Laplacian sums to less: nu acts 15-20 % weaker than set.
TEST(Viscosity, ATaylorGreenVortexDecaysNearTheViscositySet) {
  for (SolverType solver : {SolverType::Dfsph, SolverType::Wcsph}) {
    const Decay d = taylorGreen(solver, 0.005f, 1e-3f);
    std::printf("%s: nu_eff / nu %.3f over 0.1 s, %.3f over 0.5 s\n", solver == SolverType::Dfsph ? "DFSPH" : "WCSPH",
                d.early, d.late);
    EXPECT_GT(d.early, 0.8) << int(solver);
    EXPECT_LT(d.early, 1.15) << int(solver);
    EXPECT_GT(d.late, 0.75) << int(solver);
    EXPECT_LT(d.late, 1.05) << int(solver);
  }
}

/// A weightless layer of fluid sliding at 0.1 m/s over a plate (DFSPH): its mean velocity and its bottom
/// and top layers' after inT, over 0.1 m/s, with the viscosity's walls at inWalls.
struct Slide {
  double mean, bottom, top;
};

Slide slide(float inWalls, double inT) {
  const float s = 0.005f, u = 0.1f;
  SceneDesc scene = test::blockScene({0, 0, 0}, {0.2f, 0.05f, 0.04f}, s);
  scene.gravity = {0, 0, 0};
  ColliderDesc plate = test::ground(0.0f);
  plate.friction = 0.0f;
  scene.colliders.push_back(plate);
  scene.effects.push_back({"viscosity", {{"nu", 1e-3f}, {"walls", inWalls}}});
  scene.solver.type = SolverType::Dfsph;
  scene.solver.maxTimeStep = 0.002f;
  auto w = test::make(scene);
  EXPECT_TRUE(w);
  if (!w) return {};
  ParticleStore& p = w->particles();
  for (uint32_t i = 0; i < p.size(); ++i) p.floats(ParticleStore::kVelX)[i] = u;
  w->advanceTo(inT);
  double sum = 0.0, bottom = 0.0, top = 0.0;
  int nb = 0, nt = 0;
  for (uint32_t i = 0; i < p.size(); ++i) {
    const float z = p.floats(ParticleStore::kPosZ)[i], vx = p.floats(ParticleStore::kVelX)[i];
    sum += vx;
    if (z < s) bottom += vx, ++nb;
    if (z > 0.03f) top += vx, ++nt;
  }
  return {sum / p.size() / u, nb ? bottom / nb / u : 0.0, nt ? top / nt / u : 0.0};
}

// Free-slip (the default) leaves a uniform slide alone. No-slip drags it from the plate up as in Stokes'
// first problem, u / U = erf(z / (2 sqrt(nu t))): over 0.2 s at nu 1e-3 the layer's mean falls to 0.61
// (the profile's mean over its 40 mm) and its top, past 30 mm, keeps 0.92. Measured: 0.657 and 0.924,
// a deficit 12 % short of the profile's, as the Taylor-Green vortex's nu is weak; the first layer, at
// s / 2 from the plate, keeps 0.18 where the profile has 0.10.
TEST(Viscosity, ANoSlipPlateDragsTheFluidSlidingOverIt) {
  const Slide free = slide(0.0f, 0.2), noSlip = slide(1.0f, 0.2);
  std::printf("mean / bottom / top velocity over 0.1 m/s after 0.2 s: free-slip %.3f / %.3f / %.3f, no-slip %.3f / %.3f / %.3f\n",
              free.mean, free.bottom, free.top, noSlip.mean, noSlip.bottom, noSlip.top);
  // Stokes' profile averaged over the layer's depth, and over its top (30-40 mm).
  const double depth = 0.04, delta = 2.0 * std::sqrt(1e-3 * 0.2);
  double mean = 0.0, top = 0.0;
  constexpr int kSteps = 400;
  for (int k = 0; k < kSteps; ++k) {
    const double z = depth * (k + 0.5) / kSteps;
    mean += std::erf(z / delta) / kSteps;
    if (z > 0.03) top += std::erf(z / delta) / (kSteps / 4);
  }
  EXPECT_GT(free.mean, 0.99);
  EXPECT_GT(free.bottom, 0.98);
  EXPECT_NEAR(1.0 - noSlip.mean, 1.0 - mean, 0.2 * (1.0 - mean)) << "Stokes' profile's mean " << mean;
  EXPECT_NEAR(noSlip.top, top, 0.03) << "Stokes' profile at the top " << top;
  EXPECT_LT(noSlip.bottom, 0.3);
}

}  // namespace
}  // namespace sph
