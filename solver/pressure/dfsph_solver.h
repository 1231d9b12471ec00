// DfsphSolver: the two pressure solvers of Divergence-Free SPH (Bender & Koschier 2015; 2017, Algorithm 2),
// over the same packed-neighbour SIMD passes as WCSPH (passes/dfsph_passes.h). Per step:
//
//   densityAndFactor   rho_i, alpha_i and the neighbour count after the sort
//   solveDivergence    Jacobi iterations on D rho / Dt = 0 until the mean dt D rho / Dt / rho0 <= eta_v
//                      (B&K 2017 sec. 4.2); only particles with a full neighbourhood take part
//   solveDensity       Jacobi iterations on rho* = rho + dt D rho / Dt = rho0 until the mean compression
//                      (rho* - rho0) / rho0 <= eta (B&K 2017 sec. 4.1), at least two iterations
//
// Each iteration adds pressure where the fluid is still compressed at the full Jacobi rate (B&K's
// increments, omega = 1) and takes pressure back where it is expanded at only kRelaxDown of that rate, never
// below zero (a projected Jacobi: P >= 0, as IISPH, Ihmsen et al. 2014 sec. 3.2, clamps its pressures).
// Unrelaxed signed increments diverge (a 20-layer tank at omega = 1 and even 0.7); with only additions a
// solve can never drop a stale pressure, so the warm start had to be halved. Both solves keep their
// pressure per particle (persistent columns, so the sort moves them) and start the next step from
// kWarmStart of it: the warm start of B&K 2017 sec. 4.3. A scene that uses WCSPH never creates this
// solver, so it pays neither its columns nor its passes.
//
// The two constants, measured together (the pour before this change: 34 852 density iterations in 6 534 steps
// with additions only and a half warm start; DFSPH dam break and still tank at 1.25-1.5 cm with steps up
// to 10 ms, cfl 0.6):
//   kWarmStart 0.85, kRelaxDown 0.25   pour 17 435 iterations in 6 428 steps; tank and dam break calm
//   kWarmStart 0.9                     pour 15 551; the 32-layer tank at 10 ms still calm (KE 1.9 J)
//   kWarmStart 0.95 or 1               the 32-layer tank at 10 ms blows up (particles at 10 m/s)
//   kRelaxDown 0.5                     the 40-layer dam break and the tank at 5 ms blow up
//   counting expansion under pressure in the error too: stable at 1, but 31 366 pour iterations
#pragma once

#include <vector>

#include "colliders/collider.h"
#include "core/parallel.h"
#include "grid/cell_grid.h"
#include "grid/pair_list.h"
#include "passes/fluid_view.h"
#include "passes/sph_passes.h"
#include "sph/scene.h"

namespace sph {

/// What one solve did.
struct SolveReport {
  int iterations = 0;   ///< Jacobi iterations (each one density-change pass and one velocity pass)
  float error = 0.0f;   ///< final mean error: compression (rho* - rho0) / rho0, or dt (D rho / Dt) / rho0
};

/// Everything a solve reads: the step's view, grid, pool, walls and kernel.
struct DfsphContext {
  const TaskPool& pool;
  const CellGrid& grid;
  const WallSet& walls;
  const FluidView& view;
  KernelType kernel;
};

class DfsphSolver {
 public:
  /// The share of the last step's pressure each solve starts from, and the rate, relative to the
  /// compression's, at which an iteration takes back pressure where the fluid is expanded.
  static constexpr float kWarmStart = 0.85f;
  static constexpr float kRelaxDown = 0.25f;

  /// Registers the solver's columns in ioStore; inExpectedNeighbours is the count of a full neighbourhood.
  DfsphSolver(ParticleStore& ioStore, const SolverDesc& inDesc, float inExpectedNeighbours);

  /// rho_i (with walls, into the density column), alpha_i, the neighbour counts and the wall gradients.
  void computeDensityAndFactor(const DfsphContext& inCtx, ParticleStore& ioStore);
  /// Makes the velocity field divergence-free; inDt is the step the positions last moved by.
  SolveReport solveDivergence(const DfsphContext& inCtx, ParticleStore& ioStore, float inDt);
  /// Corrects the predicted velocities so that the density after a step of inDt is rho0; writes the
  /// pressure column (p = P rho^2) for output.
  SolveReport solveDensity(const DfsphContext& inCtx, ParticleStore& ioStore, float inDt);

 private:
  template <class K>
  SolveReport solve(const DfsphContext& inCtx, ParticleStore& ioStore, const K& inKernel, float inDt, bool inDivergence);

  SolverDesc m_desc;
  float m_minNeighbours = 0.0f;
  ColumnId m_alpha, m_neighbours, m_delta;   // scratch: factor, count, this iteration's pressure increment
  ColumnId m_kappa, m_kappaV;                // persistent: last P of the density and divergence solves
  float m_lastDensityDt = 0.0f, m_lastDivergenceDt = 0.0f;  // the steps they were solved for
  std::vector<float> m_pressure;             // this solve's P, reused across steps
  std::vector<float> m_index;                // float(i), the pair list's index column
  PairList m_pairs;                          // the density pass's pairs, for both solves of the step
};

}  // namespace sph
