// Per-frame output of headless runs: binary little-endian PLY particle files (ParaView and Blender read
// them: x y z, vx vy vz, density, pressure, id) and a CSV of FrameStats.
#pragma once

#include <cstdio>
#include <string>

#include "core/result.h"
#include "particles/particle_store.h"
#include "sph/world.h"

namespace sph {

/// Writes one PLY file; returns an error message naming the path on failure.
Result<bool> writePly(const std::string& inPath, const ParticleStore& inStore);

/// Appends FrameStats rows to a CSV file (header written on open).
class StatsCsv {
 public:
  ~StatsCsv();
  Result<bool> open(const std::string& inPath);
  void write(const FrameStats& inS);

 private:
  std::FILE* m_file = nullptr;
};

}  // namespace sph
