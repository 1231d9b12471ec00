// The input log's text format and its replay (see input_log.h).
#include "io/input_log.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "sph/world.h"

namespace sph {

namespace {
constexpr const char* kHeader = "teapour input log 1";
}  // namespace

std::string formatInputLog(const InputLog& inLog) {
  std::string out = std::string(kHeader) + "\n";
  char line[128];
  for (const InputEvent& e : inLog.events) {
    switch (e.kind) {
      case InputEvent::Kind::Tilt:
        std::snprintf(line, sizeof line, "%.17g tilt %d %.9g\n", e.time, e.collider, double(e.degrees));
        break;
      case InputEvent::Kind::Refill: std::snprintf(line, sizeof line, "%.17g refill\n", e.time); break;
      case InputEvent::Kind::Empty: std::snprintf(line, sizeof line, "%.17g empty\n", e.time); break;
      case InputEvent::Kind::Effect:
        std::snprintf(line, sizeof line, "%.17g effect %d %s\n", e.time, e.collider, e.degrees != 0.0f ? "on" : "off");
        break;
      case InputEvent::Kind::Tolerance: std::snprintf(line, sizeof line, "%.17g tolerance %.9g\n", e.time, double(e.degrees)); break;
      case InputEvent::Kind::Temperature:
        std::snprintf(line, sizeof line, "%.17g temperature %.9g\n", e.time, double(e.degrees));
        break;
    }
    out += line;
  }
  if (inLog.end >= 0.0) {
    std::snprintf(line, sizeof line, "%.17g end\n", inLog.end);
    out += line;
  }
  return out;
}

Result<InputLog> parseInputLog(const std::string& inText, const std::string& inFileName) {
  std::istringstream in(inText);
  std::string line;
  Errors errors;
  InputLog log;
  if (!std::getline(in, line) || line != kHeader)
    return Errors{inFileName + ": line 1: expected \"" + kHeader + "\" (not an input log written by teapour_view --record)"};
  int number = 1;
  double last = 0.0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    const std::string where = inFileName + ": line " + std::to_string(number) + ": ";
    std::istringstream words(line);
    InputEvent e;
    std::string kind, extra;
    if (!(words >> e.time) || !std::isfinite(e.time) || e.time < 0.0) {
      errors.push_back(where + "expected a time in seconds >= 0 first, found \"" + line + "\"");
      continue;
    }
    if (e.time < last) {
      errors.push_back(where + "times must not decrease (the line before is at " + std::to_string(last) + " s)");
      continue;
    }
    last = e.time;
    words >> kind;
    if (log.end >= 0.0) {
      errors.push_back(where + "nothing may follow \"end\"");
      continue;
    }
    if (kind == "end") {
      log.end = e.time;
      if (words >> extra) errors.push_back(where + "unexpected \"" + extra + "\" after the event");
      continue;
    }
    if (kind == "tilt") {
      e.kind = InputEvent::Kind::Tilt;
      if (!(words >> e.collider >> e.degrees) || e.collider < 0 || !std::isfinite(e.degrees) || std::abs(e.degrees) > 3600.0f) {
        errors.push_back(where + "expected \"tilt <collider index> <degrees within +-3600>\"");
        continue;
      }
    } else if (kind == "refill") {
      e.kind = InputEvent::Kind::Refill;
    } else if (kind == "empty") {
      e.kind = InputEvent::Kind::Empty;
    } else if (kind == "effect") {
      e.kind = InputEvent::Kind::Effect;
      std::string state;
      if (!(words >> e.collider >> state) || e.collider < 0 || (state != "on" && state != "off")) {
        errors.push_back(where + "expected \"effect <index in /effects> on|off\"");
        continue;
      }
      e.degrees = state == "on" ? 1.0f : 0.0f;
    } else if (kind == "temperature") {
      e.kind = InputEvent::Kind::Temperature;
      if (!(words >> e.degrees) || !(e.degrees >= -40.0f && e.degrees <= 100.0f)) {
        errors.push_back(where + "expected \"temperature <degrees Celsius in [-40, 100]>\"");
        continue;
      }
    } else if (kind == "tolerance") {
      e.kind = InputEvent::Kind::Tolerance;
      if (!(words >> e.degrees) || !(e.degrees >= 1e-6f && e.degrees <= 0.1f)) {
        errors.push_back(where + "expected \"tolerance <eta in [1e-6, 0.1]>\"");
        continue;
      }
    } else {
      errors.push_back(where + "unknown event \"" + kind + "\"; valid: tilt, refill, empty, effect, tolerance, temperature, end");
      continue;
    }
    if (words >> extra) {
      errors.push_back(where + "unexpected \"" + extra + "\" after the event");
      continue;
    }
    log.events.push_back(e);
  }
  if (!errors.empty()) return errors;
  return log;
}

Result<InputLog> readInputLog(const std::string& inPath) {
  std::ifstream in(inPath, std::ios::binary);
  if (!in) return Errors{inPath + ": cannot open the input log (check the path)"};
  std::ostringstream text;
  text << in.rdbuf();
  return parseInputLog(text.str(), inPath);
}

Result<bool> writeInputLog(const std::string& inPath, const InputLog& inLog) {
  const std::string tmp = inPath + ".tmp", text = formatInputLog(inLog);
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) return Errors{inPath + ": cannot write the input log (check the folder)"};
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !written || std::rename(tmp.c_str(), inPath.c_str()) != 0) {
    std::remove(tmp.c_str());
    return Errors{inPath + ": could not write the input log whole (check free space)"};
  }
  return true;
}

Result<bool> applyInput(World& ioWorld, const InputEvent& inEvent) {
  switch (inEvent.kind) {
    case InputEvent::Kind::Tilt: return ioWorld.steer(static_cast<std::size_t>(inEvent.collider), inEvent.degrees);
    case InputEvent::Kind::Refill: ioWorld.refill(); return true;
    case InputEvent::Kind::Empty: ioWorld.removeAllParticles(); return true;
    case InputEvent::Kind::Effect: return ioWorld.setEffectOn(static_cast<std::size_t>(inEvent.collider), inEvent.degrees != 0.0f);
    case InputEvent::Kind::Tolerance: return ioWorld.setDensityTolerance(inEvent.degrees);
    case InputEvent::Kind::Temperature: return ioWorld.setPourTemperature(inEvent.degrees);
  }
  return true;
}

Result<bool> applyInputs(World& ioWorld, const InputLog& inLog, std::size_t& ioNext) {
  while (ioNext < inLog.events.size() && inLog.events[ioNext].time <= ioWorld.time() + 1e-9) {
    if (auto ok = applyInput(ioWorld, inLog.events[ioNext]); !ok)
      return Errors{"input event " + std::to_string(ioNext + 1) + " at " + std::to_string(inLog.events[ioNext].time) +
                    " s: " + ok.message().substr(0, ok.message().size() - 1)};
    ++ioNext;
  }
  return true;
}

}  // namespace sph
