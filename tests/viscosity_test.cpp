// The viscosity effect's nu, measured: a Taylor-Green vortex in a free-slip box (weightless, frictionless
// walls) is an exact Navier-Stokes solution, u = U sin(kx) cos(kz), w = -U cos(kx) sin(kz) with
// k = pi / L, whose amplitude decays as exp(-2 nu k^2 t). The walls are free-slip for the viscosity too
// (its sum has no wall term), as the solution's are. The amplitude is the velocity field projected onto
// the mode, so the other modes the particles' noise adds do not enter.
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

}  // namespace
}  // namespace sph
