// Per-frame output of headless runs: binary little-endian PLY particle files (ParaView and Blender read
// them: x y z, vx vy vz, density, pressure, id) and a CSV of FrameStats.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "sph/result.h"
#include "particles/particle_store.h"
#include "sph/world.h"

namespace sph {

/// Writes one PLY file; returns an error message naming the path on failure.
Result<bool> writePly(const std::string& inPath, const ParticleStore& inStore);

/// Appends FrameStats rows to a CSV file (header written on open).
class StatsCsv {
 public:
  ~StatsCsv();
  /// Creates the file with the core columns and one per probe.
  Result<bool> open(const std::string& inPath, const std::vector<ProbeType>& inProbes);
  /// One row: the stats and the probes' values (measureProbes), in open()'s order.
  void write(const FrameStats& inS, const std::vector<float>& inProbes);

 private:
  std::FILE* m_file = nullptr;
};

}  // namespace sph
