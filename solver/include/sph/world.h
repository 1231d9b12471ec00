// World: one simulation. It owns its particles, grid, thread pool, colliders and effects, so any number
// of worlds coexist in one process (no singletons, no static state). Typical use:
//
//   auto world = sph::World::create(scene, /*threads=*/2);       // Result: errors name the problem
//   while (world.value()->time() < scene.duration)
//     world.value()->advanceTo(world.value()->time() + 1.0 / scene.frameRate);
//
// step() is the stage sequence in step.cpp; advanceTo() takes adaptive substeps to land exactly on a
// frame time.
#pragma once

#include <memory>
#include <vector>

#include "colliders/collider.h"
#include "core/parallel.h"
#include "core/result.h"
#include "effects/effect.h"
#include "emitters/emitter.h"
#include "grid/cell_grid.h"
#include "particles/particle_store.h"
#include "pressure/dfsph_solver.h"
#include "sph/scene.h"
#include "sph/status.h"

namespace sph {

/// Statistics of the current state (one CSV row per frame).
struct FrameStats {
  double time = 0;
  uint32_t particles = 0;
  double kineticEnergy = 0;       ///< [J]
  float maxDensityError = 0;      ///< max (rho - rho0) / rho0 over particles (compression)
  float meanDensityError = 0;     ///< mean max(rho - rho0, 0) / rho0
  float maxSpeed = 0;             ///< [m/s]
  float dt = 0;                   ///< last step [s]
  uint64_t steps = 0;
  float surgeFront = 0;           ///< max x of the fluid minus the first block's min x [m]
  float columnHeight = 0;         ///< max z near the first block's min-x wall minus its min z [m]
  uint64_t densityIterations = 0, divergenceIterations = 0;  ///< DFSPH iterations since creation
  uint64_t emitted = 0;           ///< particles the emitters have added since creation
};

/// One SPH simulation.
class World {
 public:
  /// Builds the world from a scene; inThreads <= 0 uses every hardware thread.
  static Result<std::unique_ptr<World>> create(const SceneDesc& inScene, int inThreads = 0);
  ~World();

  /// One adaptive step of at most inMaxDt seconds.
  StepStatus step(float inMaxDt);
  /// Steps until time() == inTime (the last substep is shortened to land on it). Flags are OR-ed.
  StepStatus advanceTo(double inTime);

  double time() const { return m_time; }
  uint64_t steps() const { return m_steps; }
  const SceneDesc& scene() const { return m_scene; }
  const ParticleStore& particles() const { return m_store; }
  /// Mutable access for tests and tools that set up states by hand.
  ParticleStore& particles() { return m_store; }
  const TaskPool& pool() const { return m_pool; }
  const CellGrid& grid() const { return m_grid; }
  const std::vector<Primitive>& primitives() const { return m_prims; }
  const std::vector<Emitter>& emitters() const { return m_emitters; }
  /// Effects created from the scene, in run order.
  const std::vector<std::unique_ptr<Effect>>& effects() const { return m_effects; }
  /// Accumulated stage times since creation or resetStageTimes().
  const StageTimes& stageTimes() const { return m_times; }
  void resetStageTimes() { m_times = StageTimes{}; }
  /// Support radius h [m], particle spacing and the speed of sound in use.
  float supportRadius() const { return m_h; }
  float speedOfSound() const { return m_cs; }
  /// Statistics of the current state.
  FrameStats stats() const;
  /// A hash of positions and velocities in id order (determinism checks).
  uint64_t stateHash() const;

 private:
  World(const SceneDesc& inScene, int inThreads);
  StepStatus stepWcsph(float inMaxDt);
  StepStatus stepDfsph(float inMaxDt);
  void sortByCell();
  void computeDensityPass();
  void computeForcesPass();
  void applyNonPressureForces();
  float chooseTimeStep(float inMaxDt, StepStatus& ioStatus);
  void collidePass(float inDt, StepStatus& ioStatus);
  void poseBodies(double inT);
  void emitPass(float inDt);

  SceneDesc m_scene;
  TaskPool m_pool;
  ParticleStore m_store;
  CellGrid m_grid;
  std::vector<Primitive> m_prims;
  WallKernelTable m_wallTable;
  std::vector<std::unique_ptr<Effect>> m_effects;
  std::unique_ptr<DfsphSolver> m_dfsph;  ///< only for DFSPH scenes
  std::vector<Emitter> m_emitters;
  uint32_t m_nextId = 0;
  ColumnId m_pOverRho2, m_vol, m_wgx, m_wgy, m_wgz;
  ColumnId m_clearance;  // wall clearance at the density pass, for collide's skip (scratch, per step)
  float m_h = 0, m_cs = 0, m_tait = 0, m_lastDt = 0;
  double m_time = 0;
  uint64_t m_steps = 0;
  uint64_t m_densityIterations = 0, m_divergenceIterations = 0;
  StageTimes m_times;
};

}  // namespace sph
