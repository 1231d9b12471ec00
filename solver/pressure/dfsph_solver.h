// DfsphSolver: the two pressure solvers of Divergence-Free SPH (Bender & Koschier 2015; 2017, Algorithm 2),
// over the same packed-neighbour SIMD passes as WCSPH (passes/dfsph_passes.h). Per step:
//
//   densityAndFactor   rho_i, alpha_i and the neighbour count after the sort
//   solveDivergence    Jacobi iterations on D rho / Dt = 0 until the mean dt D rho / Dt / rho0 <= eta_v
//                      (B&K 2017 sec. 4.2); only particles with a full neighbourhood take part. At a
//                      cap of one iteration with a warm-started density solve, its velocity pass is
//                      left to the density solve's warm-start pass (one pass for both; see solve())
//   solveDensity       Jacobi iterations on rho* = rho + dt D rho / Dt = rho0 until the mean compression
//                      (rho* - rho0) / rho0 <= eta (B&K 2017 sec. 4.1), at least two iterations
//
// Each iteration only adds pressure where the fluid is still compressed (B&K's clamp rho* >= rho0), so an
// iteration cannot oscillate: this is what keeps the unrelaxed Jacobi stable (with signed increments it
// diverges on a 20-layer tank at omega = 1 and even 0.7, measured). Both solves keep their pressure per
// particle (persistent columns, so the sort moves them) and start the next step from half of it where
// the fluid is compressed: the warm start of B&K 2017 sec. 4.3. A scene that uses WCSPH never creates
// this solver, so it pays neither its columns nor its passes.
//
// Tried in the fifth session and dropped: taking pressure back at a quarter of the Jacobi rate where the
// fluid is expanded, never below zero, with a 0.85 warm start. It halved the pour's iterations, but the
// benchmark's 1M-particle column, 158 layers deep, blew up within 21 steps, with a half warm start too
// (PROFILING.md has the figures).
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
  bool measured = true; ///< error is after the last iteration (false: before it, the cap skipped the check)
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
  /// Registers the solver's columns in ioStore; inExpectedNeighbours is the count of a full neighbourhood.
  DfsphSolver(ParticleStore& ioStore, const SolverDesc& inDesc, float inExpectedNeighbours);

  /// rho_i (with walls, into the density column), alpha_i, the neighbour counts and the wall gradients.
  void computeDensityAndFactor(const DfsphContext& inCtx, ParticleStore& ioStore);
  /// Makes the velocity field divergence-free; inDt is the step the positions last moved by.
  SolveReport solveDivergence(const DfsphContext& inCtx, ParticleStore& ioStore, float inDt);
  /// Corrects the predicted velocities so that the density after a step of inDt is rho0; writes the
  /// pressure column (p = P rho^2) for output.
  SolveReport solveDensity(const DfsphContext& inCtx, ParticleStore& ioStore, float inDt);
  /// Makes the density pass also store each pair's distance (for effects that read the pair list).
  void listDistances(bool inOn) { m_pairs.distances = inOn; }
  /// The pair list and the (v, V) records as the last solve left them, if the list has distances and
  /// no density pass has run since; empty otherwise. Valid until the velocities change.
  ListedPairs listedAfterSolve() const {
    return m_recordsCurrent && m_pairs.distances ? ListedPairs{&m_pairs, m_vxyz.data()} : ListedPairs{};
  }

 private:
  template <class K>
  SolveReport solve(const DfsphContext& inCtx, ParticleStore& ioStore, const K& inKernel, float inDt, bool inDivergence);

  SolverDesc m_desc;
  float m_minNeighbours = 0.0f;
  ColumnId m_alpha, m_neighbours, m_delta;   // scratch: factor, count, this iteration's pressure increment
  ColumnId m_fluidDrho;                      // scratch: the fluid's share of D rho / Dt after the divergence solve
  ColumnId m_kappa, m_kappaV;                // persistent: last P of the density and divergence solves
  float m_lastDensityDt = 0.0f, m_lastDivergenceDt = 0.0f;  // the steps they were solved for
  std::vector<float> m_pressure;             // this solve's P, reused across steps
  std::vector<float> m_index;                // float(4 i), the pair list's offset column (PairBlock::j)
  std::vector<float> m_vxyz;                 // (vx, vy, vz, V) records, for the listed passes
  bool m_recordsCurrent = false;             // m_vxyz holds the velocities the last solve left
  bool m_fluidDrhoCurrent = false;           // m_fluidDrho is this step's, from its divergence solve
  float m_pendingDt = 0.0f;                  // > 0: the divergence solve's increment, still in m_delta, waits
                                             // for the density solve's warm-start velocity pass (solved for this dt)
  PairList m_pairs;                          // the density pass's pairs, for both solves of the step
  float m_gradRadius = 0.0f, m_maxGrad = 0.0f;  // the largest |grad W| for this kernel and support radius
  KernelType m_gradKernel = KernelType::CubicSpline;
};

}  // namespace sph
