// Binary and ASCII STL parsing with precise errors; see stl_loader.h.
#include "io/stl_loader.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace sph {
namespace {

constexpr std::size_t kHeader = 84, kRecord = 50;
// Far beyond any real model (1.6 GB of binary STL); a count above it is a corrupt header.
constexpr uint64_t kMaxTriangles = 32'000'000;

bool degenerate(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 u = b - a, v = c - a;
  const Vec3 n{u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x};
  return dot(n, n) == 0.0f;
}

Result<StlMesh> parseBinary(const std::string& inBytes, const std::string& inName, uint32_t inCount) {
  StlMesh out;
  out.binary = true;
  out.soup.vertices.reserve(std::size_t(inCount) * 3);
  for (uint32_t t = 0; t < inCount; ++t) {
    const std::size_t at = kHeader + std::size_t(t) * kRecord;
    float f[12];
    std::memcpy(f, inBytes.data() + at, sizeof f);  // normal (ignored: recomputed), then 3 vertices
    for (int k = 3; k < 12; ++k)
      if (!std::isfinite(f[k]))
        return Errors{inName + ": byte " + std::to_string(at + 4 * k) + " (triangle " + std::to_string(t) +
                      "): coordinate is not a finite number"};
    const Vec3 a{f[3], f[4], f[5]}, b{f[6], f[7], f[8]}, c{f[9], f[10], f[11]};
    if (degenerate(a, b, c)) {
      ++out.skippedDegenerate;
      continue;
    }
    out.soup.vertices.insert(out.soup.vertices.end(), {a, b, c});
  }
  return out;
}

Result<StlMesh> parseAscii(const std::string& inBytes, const std::string& inName) {
  StlMesh out;
  std::istringstream in(inBytes);
  std::string line;
  int lineNo = 0;
  std::vector<Vec3> tri;
  bool sawSolid = false, sawFacet = false;
  while (std::getline(in, line)) {
    ++lineNo;
    std::istringstream words(line);
    std::string w;
    if (!(words >> w)) continue;
    if (w == "solid") {
      sawSolid = true;
    } else if (w == "facet") {
      sawFacet = true;
      tri.clear();
    } else if (w == "vertex") {
      double x, y, z;
      if (!(words >> x >> y >> z))
        return Errors{inName + ": line " + std::to_string(lineNo) + ": expected 'vertex x y z', found '" + line + "'"};
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z) || std::abs(x) > 3e38 || std::abs(y) > 3e38 ||
          std::abs(z) > 3e38)
        return Errors{inName + ": line " + std::to_string(lineNo) + ": coordinate is not a finite float"};
      tri.push_back({float(x), float(y), float(z)});
    } else if (w == "endfacet") {
      if (tri.size() != 3)
        return Errors{inName + ": line " + std::to_string(lineNo) + ": a facet needs exactly 3 vertices, found " +
                      std::to_string(tri.size())};
      if (degenerate(tri[0], tri[1], tri[2])) {
        ++out.skippedDegenerate;
      } else {
        out.soup.vertices.insert(out.soup.vertices.end(), tri.begin(), tri.end());
      }
    } else if (w == "outer" || w == "endloop" || w == "endsolid") {
    } else if (!sawSolid) {
      break;
    } else {
      return Errors{inName + ": line " + std::to_string(lineNo) + ": unexpected '" + w +
                    "' (ASCII STL has solid, facet, outer loop, vertex, endloop, endfacet, endsolid)"};
    }
  }
  if (!sawSolid || (!sawFacet && out.soup.vertices.empty()))
    return Errors{inName + ": not an STL file (neither 84 + 50 n bytes of binary STL nor ASCII 'solid ... facet')"};
  return out;
}

}  // namespace

Result<StlMesh> parseStl(const std::string& inBytes, const std::string& inName) {
  Result<StlMesh> r = Errors{};
  if (inBytes.size() >= kHeader) {
    uint32_t count = 0;
    std::memcpy(&count, inBytes.data() + 80, 4);
    const uint64_t expected = kHeader + uint64_t(count) * kRecord;
    if (expected == inBytes.size()) {
      if (count > kMaxTriangles)
        return Errors{inName + ": binary header says " + std::to_string(count) + " triangles (limit " +
                      std::to_string(kMaxTriangles) + ")"};
      r = parseBinary(inBytes, inName, count);
    } else if (inBytes.compare(0, 5, "solid") == 0 && inBytes.find("facet") != std::string::npos) {
      r = parseAscii(inBytes, inName);
    } else {
      // Not ASCII and the size disagrees with the header: report what a binary reader would see.
      const uint64_t holds = (inBytes.size() - kHeader) / kRecord;
      return Errors{inName + ": binary header says " + std::to_string(count) + " triangles (" +
                    std::to_string(expected) + " bytes), file holds " + std::to_string(inBytes.size()) + " bytes (" +
                    std::to_string(holds) + " whole triangles): truncated or not an STL file"};
    }
  } else if (inBytes.compare(0, 5, "solid") == 0) {
    r = parseAscii(inBytes, inName);
  } else {
    return Errors{inName + ": " + std::to_string(inBytes.size()) +
                  " bytes is too short for binary STL (84-byte header) and it is not ASCII STL"};
  }
  if (!r) return r;
  StlMesh& m = r.value();
  if (m.skippedDegenerate > 0)
    m.warnings.push_back(inName + ": skipped " + std::to_string(m.skippedDegenerate) + " degenerate (zero-area) triangles");
  if (m.soup.vertices.empty()) return Errors{inName + ": the mesh has no (non-degenerate) triangles"};
  if (!isWatertight(weld(m.soup)))
    m.warnings.push_back(inName + ": the mesh is not watertight (some edges are not shared by exactly two triangles); "
                                  "an inside/outside test on it may be wrong");
  return r;
}

Result<StlMesh> loadStl(const std::string& inPath) {
  std::ifstream in(inPath, std::ios::binary);
  if (!in) return Errors{inPath + ": cannot open the STL file (check the path)"};
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return parseStl(bytes.str(), inPath);
}

Result<bool> writeStlBinary(const std::string& inPath, const IndexedMesh& inMesh) {
  std::ofstream out(inPath, std::ios::binary);
  if (!out) return Errors{inPath + ": cannot write"};
  char header[80] = "teapour binary STL";
  out.write(header, 80);
  const uint32_t n = inMesh.triangles();
  out.write(reinterpret_cast<const char*>(&n), 4);
  for (uint32_t t = 0; t < n; ++t) {
    const Vec3 a = inMesh.positions[inMesh.indices[3 * t]], b = inMesh.positions[inMesh.indices[3 * t + 1]],
               c = inMesh.positions[inMesh.indices[3 * t + 2]];
    const Vec3 u = b - a, v = c - a;
    const Vec3 nrm = normalize({u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x});
    const float f[12] = {nrm.x, nrm.y, nrm.z, a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z};
    out.write(reinterpret_cast<const char*>(f), 48);
    const uint16_t attr = 0;
    out.write(reinterpret_cast<const char*>(&attr), 2);
  }
  return out.good() ? Result<bool>(true) : Result<bool>(Errors{inPath + ": write failed"});
}

Result<bool> loadMeshes(std::vector<ColliderDesc>& ioColliders, std::vector<std::string>& ioWarnings) {
  Errors errors;
  for (ColliderDesc& c : ioColliders) {
    if (c.type != ColliderType::Mesh || c.mesh) continue;
    auto stl = loadStl(c.file);
    if (!stl) {
      errors.insert(errors.end(), stl.errors().begin(), stl.errors().end());
      continue;
    }
    ioWarnings.insert(ioWarnings.end(), stl.value().warnings.begin(), stl.value().warnings.end());
    c.mesh = std::make_shared<const IndexedMesh>(weld(stl.value().soup));
  }
  if (!errors.empty()) return errors;
  return true;
}

}  // namespace sph
