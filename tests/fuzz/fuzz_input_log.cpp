// libFuzzer target: the input log's parser (parseInputLog, what teapour_render --replay and teapour_view
// --script read) on arbitrary bytes. Every input must give a log or errors naming the file and the line;
// a parsed log must print back to text that parses to the same events (times round-trip exactly).
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/input_log.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* inData, std::size_t inSize) {
  const std::string text(reinterpret_cast<const char*>(inData), inSize);
  auto log = sph::parseInputLog(text, "fuzz.inputs");
  if (!log) {
    for (const std::string& e : log.errors())
      if (e.rfind("fuzz.inputs: line ", 0) != 0) __builtin_trap();
    return 0;
  }
  auto again = sph::parseInputLog(sph::formatInputLog(log.value()), "again.inputs");
  if (!again || again.value().events.size() != log.value().events.size() || again.value().end != log.value().end)
    __builtin_trap();
  for (std::size_t k = 0; k < log.value().events.size(); ++k) {
    const sph::InputEvent &a = log.value().events[k], &b = again.value().events[k];
    if (a.kind != b.kind || a.time != b.time || a.collider != b.collider || a.degrees != b.degrees) __builtin_trap();
  }
  return 0;
}
