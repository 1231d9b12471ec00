// libFuzzer target: the scene loader's JSON parser and schema (parseScene) on arbitrary bytes. Every input
// must give a scene or errors naming the file; none may crash, hang or allocate without bound. World::create
// is not called: a valid scene may ask for up to the particle limit, which is a run, not a parse.
#include <cstddef>
#include <cstdint>
#include <string>

#include "io/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* inData, std::size_t inSize) {
  const std::string text(reinterpret_cast<const char*>(inData), inSize);
  auto scene = sph::parseScene(text, "fuzz.json");
  if (!scene) {
    // Every error names the file, as the loader promises.
    for (const std::string& e : scene.errors())
      if (e.rfind("fuzz.json", 0) != 0) __builtin_trap();
  }
  return 0;
}
