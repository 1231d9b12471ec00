// PLY and CSV writers (see frame_writer.h). The PLY body is written in little-endian order explicitly,
// and files are written to "<name>.tmp" then renamed, so a crash never leaves a half-written frame.
#include "io/frame_writer.h"

#include "probes/probes.h"

#include <bit>
#include <cerrno>
#include <cstring>
#include <vector>

namespace sph {

static_assert(std::endian::native == std::endian::little, "PLY writer assumes a little-endian host");

Result<bool> writePly(const std::string& inPath, const ParticleStore& inStore) {
  const std::string tmp = inPath + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) return Errors{inPath + ": cannot write (" + std::strerror(errno) + "); check --out"};
  const uint32_t n = inStore.size();
  std::fprintf(f,
               "ply\nformat binary_little_endian 1.0\ncomment teapour particles\nelement vertex %u\n"
               "property float x\nproperty float y\nproperty float z\n"
               "property float vx\nproperty float vy\nproperty float vz\n"
               "property float density\nproperty float pressure\nproperty uint id\nend_header\n",
               n);
  using S = ParticleStore;
  const ColumnId cols[] = {S::kPosX, S::kPosY, S::kPosZ, S::kVelX, S::kVelY, S::kVelZ, S::kDensity, S::kPressure, S::kId};
  constexpr int kCols = 9;
  std::vector<uint32_t> row(std::size_t(kCols) * 4096);
  bool ok = true;
  for (uint32_t begin = 0; begin < n && ok; begin += 4096) {
    const uint32_t end = std::min(n, begin + 4096);
    for (uint32_t i = begin; i < end; ++i)
      for (int c = 0; c < kCols; ++c) row[std::size_t(i - begin) * kCols + c] = inStore.uints(cols[c])[i];
    ok = std::fwrite(row.data(), 4 * kCols, end - begin, f) == end - begin;
  }
  ok = (std::fclose(f) == 0) && ok;
  if (!ok || std::rename(tmp.c_str(), inPath.c_str()) != 0) {
    std::remove(tmp.c_str());
    return Errors{inPath + ": write failed (" + std::strerror(errno) + "); is the disk full?"};
  }
  return true;
}

StatsCsv::~StatsCsv() {
  if (m_file != nullptr) std::fclose(m_file);
}

Result<bool> StatsCsv::open(const std::string& inPath, const std::vector<ProbeType>& inProbes) {
  m_file = std::fopen(inPath.c_str(), "w");
  if (m_file == nullptr) return Errors{inPath + ": cannot write (" + std::strerror(errno) + "); check --out"};
  std::fprintf(m_file,
               "time,particles,kinetic_energy,max_density_error,mean_density_error,max_speed,dt,steps,"
               "density_iterations,divergence_iterations");
  for (ProbeType p : inProbes) std::fprintf(m_file, ",%s", probeName(p));
  std::fputc('\n', m_file);
  return true;
}

void StatsCsv::write(const FrameStats& inS, const std::vector<float>& inProbes) {
  if (m_file == nullptr) return;
  std::fprintf(m_file, "%.6f,%u,%.9g,%.6g,%.6g,%.6g,%.6g,%llu,%llu,%llu", inS.time, inS.particles,
               inS.kineticEnergy, inS.maxDensityError, inS.meanDensityError, inS.maxSpeed, inS.dt,
               static_cast<unsigned long long>(inS.steps), static_cast<unsigned long long>(inS.densityIterations),
               static_cast<unsigned long long>(inS.divergenceIterations));
  for (float v : inProbes) std::fprintf(m_file, ",%.6g", v);
  std::fputc('\n', m_file);
  std::fflush(m_file);
}

}  // namespace sph
