// World::Impl: everything one simulation owns, and the stages of its step (step.cpp). Internal: programs
// see it only through sph/world.h.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "colliders/collider.h"
#include "core/parallel.h"
#include "effects/effect.h"
#include "emitters/emitter.h"
#include "grid/cell_grid.h"
#include "particles/particle_store.h"
#include "passes/fluid_view.h"
#include "pressure/dfsph_solver.h"
#include "sph/world.h"

namespace sph {

class StageTimer;

class World::Impl {
 public:
  Impl(const SceneDesc& inScene, int inThreads);

  /// One step of at most inMaxDt; inEndsCall: taking all of inMaxDt ends the caller's request (advanceTo's
  /// halved stretch does not), so DFSPH writes out its averaged pressure.
  StepStatus step(float inMaxDt, bool inEndsCall = true);
  StepStatus advanceTo(double inTime, const std::atomic<bool>* inStop);
  FrameStats stats() const;
  uint64_t stateHash() const;
  std::vector<uint8_t> saveState() const;
  Result<bool> restoreState(std::span<const uint8_t> inBytes);
  /// A hash of what the scene fixed at creation (support radius, speed of sound, columns, solids,
  /// emitters, effects): a state saved by a world of another scene does not match it.
  uint64_t fingerprint() const;

  /// Fills the scene's blocks with particles of mass inMass; outTopZ and outLowZ bound the fluid.
  Result<bool> fillBlocks(float inMass, float& outTopZ, float& outLowZ, float& outMaxV);
  /// The speed of sound the scene asks for, or 10 x the fastest speed it can reach.
  float chooseSpeedOfSound(float inTopZ, float inLowZ, float inMaxV) const;
  /// Moving colliders take their pose for time t.
  void poseBodies(double inT);
  /// Poses the moving bodies for t and returns how far any point of their fields moved (0 when none moves).
  float poseBodiesMeasured(double inT);

  SceneDesc m_scene;
  TaskPool m_pool;
  ParticleStore m_store;
  CellGrid m_grid;
  std::vector<Primitive> m_prims;
  WallKernelTable m_wallTable;
  std::vector<std::unique_ptr<Effect>> m_effects;
  std::vector<uint8_t> m_effectOn;  ///< each effect switched on (World::setEffectOn); all are at creation
  std::unique_ptr<DfsphSolver> m_dfsph;  ///< only for DFSPH scenes
  std::vector<Emitter> m_emitters;
  uint32_t m_nextId = 0;
  ColumnId m_pOverRho2, m_vol, m_wgx, m_wgy, m_wgz;
  ColumnId m_clearance;  ///< wall clearance at the density pass, for collide's skip (scratch, per step)
  bool m_wantNearWalls = false;         ///< an effect reads the wall pieces near each particle
  std::vector<NearWalls> m_nearWalls;   ///< those pieces, per particle of the step's density pass
  float m_h = 0, m_cs = 0, m_tait = 0, m_lastDt = 0;
  double m_time = 0;
  uint64_t m_steps = 0;
  uint64_t m_densityIterations = 0, m_divergenceIterations = 0;
  StageTimes m_times;

 private:
  StepStatus stepWcsph(float inMaxDt, StageTimer& ioTimer);
  StepStatus stepDfsph(float inMaxDt, bool inEndsCall, StageTimer& ioTimer);
  FluidView view() { return makeFluidView(m_store, m_pOverRho2, m_vol, m_wgx, m_wgy, m_wgz); }
  void sortByCell();
  void computeDensityPass();
  /// The walls as the density pass sees them, with the columns it writes.
  WallSet wallSet();
  void computeForcesPass();
  void applyForceEffects(const NeighbourSource& inNeighbours, bool inSkipFused);
  void applyVelocityEffects(float inDt);
  float fusedViscosity() const;
  float chooseTimeStep(float inMaxDt, StepStatus& ioStatus);
  float dfsphTimeStep(float inMaxDt, float inStable, StepStatus& ioStatus) const;
  float wcsphTimeStep(float inMaxDt, float inStable, StepStatus& ioStatus) const;
  void collidePass(float inDt, StepStatus& ioStatus);
  void emitPass(float inDt);
};

}  // namespace sph
