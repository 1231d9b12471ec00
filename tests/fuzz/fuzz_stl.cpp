// libFuzzer target: the STL loader (binary, detected by size, and ASCII) on arbitrary bytes, and the
// welding and watertightness test on what it accepts.
#include <cstddef>
#include <cstdint>
#include <string>

#include "geometry/triangle_mesh.h"
#include "io/stl_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* inData, std::size_t inSize) {
  const std::string bytes(reinterpret_cast<const char*>(inData), inSize);
  auto stl = sph::parseStl(bytes, "fuzz.stl");
  if (stl) {
    const sph::IndexedMesh mesh = sph::weld(stl.value().soup);
    (void)sph::isWatertight(mesh);
  }
  return 0;
}
