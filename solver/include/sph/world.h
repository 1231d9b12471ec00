// World: one simulation. It owns its particles, grid, thread pool, colliders and effects, so any number
// of worlds coexist in one process (no singletons, no static state). Typical use:
//
//   auto world = sph::World::create(scene, /*threads=*/2);       // Result: errors name the problem
//   while (world.value()->time() < scene.duration)
//     world.value()->advanceTo(world.value()->time() + 1.0 / scene.frameRate);
//
// step() is the stage sequence in step.cpp; advanceTo() takes adaptive substeps to land exactly on a
// frame time. This header names the library's internal types only by declaration: a program that reads
// the particles or the colliders includes their headers (particles/particle_store.h,
// colliders/collider.h); the state itself lives in World::Impl (world_impl.h).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "sph/result.h"
#include "sph/scene.h"
#include "sph/status.h"

namespace sph {

struct AirField;
class CellGrid;
class Effect;
class Emitter;
class ParticleStore;
class TaskPool;
struct Primitive;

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
  uint64_t densityIterations = 0, divergenceIterations = 0;  ///< DFSPH iterations since creation
  uint64_t emitted = 0;           ///< particles the emitters have added since creation
};

/// The particles whose position or velocity is not finite: how many, and the one with the lowest id.
struct NonFiniteParticles {
  uint32_t count = 0;
  uint32_t firstId = 0;    ///< valid when count > 0
  Vec3 position, velocity; ///< the first one's, as they are
};

/// One SPH simulation.
class World {
 public:
  /// Builds the world from a scene; inThreads <= 0 uses every hardware thread.
  static Result<std::unique_ptr<World>> create(const SceneDesc& inScene, int inThreads = 0);
  ~World();

  /// One adaptive step of at most inMaxDt seconds.
  StepStatus step(float inMaxDt);
  /// Steps until time() == inTime (the last substep is shortened to land on it). Flags are OR-ed. When
  /// inStop is set (a signal handler's request), it returns after the step in progress, short of inTime;
  /// calling it again with the same inTime continues exactly as if it had not stopped.
  StepStatus advanceTo(double inTime, const std::atomic<bool>* inStop = nullptr);

  double time() const;
  uint64_t steps() const;
  const SceneDesc& scene() const;
  const ParticleStore& particles() const;
  /// Mutable access for tests and tools that set up states by hand.
  ParticleStore& particles();
  const TaskPool& pool() const;
  const CellGrid& grid() const;
  const std::vector<Primitive>& primitives() const;
  const std::vector<Emitter>& emitters() const;
  /// Effects created from the scene, in run order.
  const std::vector<std::unique_ptr<Effect>>& effects() const;
  /// The air above the tea when the scene lists steam (sph/air_field.h), or nullptr.
  const AirField* airField() const;
  /// Accumulated stage times since creation or resetStageTimes().
  const StageTimes& stageTimes() const;
  void resetStageTimes();
  /// Support radius h [m] and the speed of sound in use [m/s].
  float supportRadius() const;
  float speedOfSound() const;
  /// Statistics of the current state.
  FrameStats stats() const;
  /// Which particles have a non-finite position or velocity (a run reports the first and stops).
  NonFiniteParticles nonFiniteParticles() const;
  /// A hash of positions and velocities in id order (determinism checks).
  uint64_t stateHash() const;
  /// The whole simulation state as bytes (world_state.cpp): every particle column in store order, the
  /// clock and counters, the pressure solver's warm start, the emitters' progress, effects' own state and
  /// the grid's key layout. restoreState() on a world created from the same scene then continues
  /// bit-identically to this one on the same thread count.
  std::vector<uint8_t> saveState() const;
  /// Takes saveState()'s bytes. Errors (another scene, damaged bytes, a non-finite value) name what is
  /// wrong and leave the world as it was.
  Result<bool> restoreState(std::span<const uint8_t> inBytes);

  // A hand on the scene (the viewer's controls; io/input_log.h records and replays them). Each acts at
  // time(), between steps, so the same calls at the same times give the same run.
  /// Collider k, which must have a motion, turns from its angle now to inDegrees at inDegreesPerSecond (a
  /// hand's pace; at least 0.05 s) and holds there: its keyframes from now on are replaced (its emitters
  /// follow the angle as before).
  Result<bool> steer(std::size_t inCollider, float inDegrees, float inDegreesPerSecond = 60.0f);
  /// The motion angle of collider k now [deg] (0 without a motion).
  float angle(std::size_t inCollider) const;
  /// Switches effect k (in the scene's order) off or on; an effect switched off runs nothing (its columns
  /// stay, its own clock waits).
  Result<bool> setEffectOn(std::size_t inEffect, bool inOn);
  bool effectOn(std::size_t inEffect) const;
  /// DFSPH's density tolerance from now on (SolverDesc::densityTolerance).
  Result<bool> setDensityTolerance(float inTolerance);
  /// The temperature [deg C] of what every emitter emits from now on (the heat effect reads it).
  Result<bool> setPourTemperature(float inCelsius);
  /// Every emitter may emit its whole volume again (the pot refilled).
  void refill();
  /// Removes every particle (the cup emptied, the spills wiped).
  void removeAllParticles();

  class Impl;

 private:
  explicit World(std::unique_ptr<Impl> inImpl);
  std::unique_ptr<Impl> m_impl;
};

}  // namespace sph
