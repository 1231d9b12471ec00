// InputLog: what a hand did to a running scene (the viewer's tilt, refill and empty), as events at
// simulated times, so that a run can be recorded live and replayed headless to the same state. A text
// file, one event per line after a header:
//
//   teapour input log 1
//   <time s> tilt <collider> <degrees>      World::steer (at a hand's 60 degrees per second)
//   <time s> refill                          World::refill
//   <time s> empty                           World::removeAllParticles
//   <time s> effect <index> on|off           World::setEffectOn
//   <time s> tolerance <eta>                 World::setDensityTolerance
//   <time s> temperature <deg C>             World::setPourTemperature
//   <time s> end                             the recording stopped here (optional, last)
//
// Times (written to round-trip exactly) do not decrease. An event acts at the first frame boundary at or after its time (the viewer logs
// the boundary it acted at), before that frame is stepped.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "sph/result.h"

namespace sph {

class World;

struct InputEvent {
  enum class Kind { Tilt, Refill, Empty, Effect, Tolerance, Temperature } kind = Kind::Tilt;
  double time = 0.0;     ///< simulated time it acts at [s]
  int collider = 0;      ///< tilt: the collider steered; effect: the effect's index
  float degrees = 0.0f;  ///< tilt: the angle it turns to; effect: 1 on, 0 off; tolerance: eta; temperature: deg C
};

struct InputLog {
  std::vector<InputEvent> events;
  double end = -1.0;  ///< when the recording stopped [s]; -1: not given
};

/// The log's text.
std::string formatInputLog(const InputLog& inLog);
/// Parses a log; errors name the file, the line and what was expected.
Result<InputLog> parseInputLog(const std::string& inText, const std::string& inFileName);
/// Reads and parses a file.
Result<InputLog> readInputLog(const std::string& inPath);
/// Writes a file whole (to a temporary, then renamed); errors name the path.
Result<bool> writeInputLog(const std::string& inPath, const InputLog& inLog);
/// Applies every event from ioNext on whose time has come (<= the world's time + 1e-9), advancing ioNext.
/// Errors (a tilt of a collider without a motion) name the event.
Result<bool> applyInputs(World& ioWorld, const InputLog& inLog, std::size_t& ioNext);
/// Applies one event now.
Result<bool> applyInput(World& ioWorld, const InputEvent& inEvent);

}  // namespace sph
