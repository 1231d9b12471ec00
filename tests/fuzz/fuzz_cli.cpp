// libFuzzer target: teapour's command line (the same definitions as the program, tools/teapour_cli.h).
// The input is split at newlines into at most 16 arguments; each parse must end in options or a
// CLI11 error, never a crash.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "teapour_cli.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* inData, std::size_t inSize) {
  std::vector<std::string> args;
  std::string current;
  for (std::size_t k = 0; k < inSize && args.size() < 16; ++k) {
    if (inData[k] == '\n') {
      args.push_back(current);
      current.clear();
    } else {
      current.push_back(static_cast<char>(inData[k]));
    }
  }
  if (args.size() < 16) args.push_back(current);
  // CLI11 takes the arguments in reverse order, the first one last.
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  const auto cl = sph::cli::makeTeapourCommandLine();
  try {
    cl->app.parse(reversed);
  } catch (const CLI::ParseError&) {
    // A bad command line is an error message, which is the point.
  }
  return 0;
}
