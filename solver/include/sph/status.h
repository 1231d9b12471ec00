// StepStatus and StageTimes: what a step reports instead of asserting (after Jolt's EPhysicsUpdateError
// and Box2D's b2Profile). The step always completes; flags say what was adjusted, counters say how often.
#pragma once

#include <cstdint>

namespace sph {

/// Bit flags of one step (or, OR-ed, of many).
enum StepFlags : uint32_t {
  kStepOk = 0,
  kDtCapped = 1u << 0,        ///< the requested max_time_step exceeded the stable step and was reduced
  kDtBelowMinimum = 1u << 1,  ///< stability asked for less than min_time_step: held at the minimum
  kNonFinite = 1u << 2,       ///< a NaN/inf was found in positions or velocities (particles reset to rest)
  kPenetration = 1u << 3,     ///< particles were projected out of colliders this step
  kSolverNotConverged = 1u << 4,  ///< a DFSPH solve stopped at max_iterations above its tolerance
};

/// Result of a step.
struct StepStatus {
  uint32_t flags = kStepOk;
  float dt = 0.0f;            ///< step taken [s]
  float stableDt = 0.0f;      ///< largest step stability allowed [s]
  uint32_t projected = 0;     ///< particles pushed out of colliders
  uint32_t nonFinite = 0;     ///< particles with non-finite state
  // DFSPH (zero for WCSPH); for many steps, iterations are summed and errors are the last step's.
  uint32_t densityIterations = 0, divergenceIterations = 0;
  float densityError = 0.0f;      ///< mean predicted compression (rho* - rho0) / rho0 when the density solve stopped
  float divergenceError = 0.0f;   ///< mean dt (D rho / Dt) / rho0 when the divergence solve stopped
};

/// Wall-clock milliseconds per stage, accumulated until reset.
struct StageTimes {
  double sort = 0, density = 0, divergence = 0, pressure = 0, forces = 0, effects = 0, integrate = 0, collide = 0, total = 0;
  uint64_t steps = 0;
};

}  // namespace sph
