// Welding (hash map on exact coordinates), smooth normals, watertightness.
#include "geometry/triangle_mesh.h"

#include <algorithm>
#include <cstring>
#include <unordered_map>

namespace sph {
namespace {

struct KeyHash {
  std::size_t operator()(const Vec3& inV) const {
    uint32_t b[3];
    std::memcpy(b, &inV, 12);
    return (std::size_t(b[0]) * 73856093u) ^ (std::size_t(b[1]) * 19349663u) ^ (std::size_t(b[2]) * 83492791u);
  }
};
struct KeyEq {
  bool operator()(const Vec3& inA, const Vec3& inB) const { return inA.x == inB.x && inA.y == inB.y && inA.z == inB.z; }
};

Vec3 cross(Vec3 a, Vec3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

}  // namespace

IndexedMesh weld(const TriangleSoup& inSoup) {
  IndexedMesh m;
  std::unordered_map<Vec3, uint32_t, KeyHash, KeyEq> index;
  index.reserve(inSoup.vertices.size());
  m.indices.reserve(inSoup.vertices.size());
  for (const Vec3& v : inSoup.vertices) {
    // -0 and +0 must weld: normalise the sign of zero.
    const Vec3 key{v.x == 0.0f ? 0.0f : v.x, v.y == 0.0f ? 0.0f : v.y, v.z == 0.0f ? 0.0f : v.z};
    auto [it, inserted] = index.emplace(key, static_cast<uint32_t>(m.positions.size()));
    if (inserted) m.positions.push_back(key);
    m.indices.push_back(it->second);
  }
  m.normals.assign(m.positions.size(), Vec3{0, 0, 0});
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
    // Unnormalised cross product = 2 x area x normal: area weighting for free.
    const Vec3 n = cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);
    for (uint32_t v : {a, b, c}) m.normals[v] = m.normals[v] + n;
  }
  for (Vec3& n : m.normals) n = normalize(n);
  return m;
}

bool isWatertight(const IndexedMesh& inMesh) {
  std::unordered_map<uint64_t, int> edges;
  for (std::size_t t = 0; t + 2 < inMesh.indices.size(); t += 3)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = inMesh.indices[t + e], b = inMesh.indices[t + (e + 1) % 3];
      ++edges[(uint64_t(std::min(a, b)) << 32) | std::max(a, b)];
    }
  for (const auto& [edge, count] : edges)
    if (count != 2) return false;
  return !edges.empty();
}

void bounds(const IndexedMesh& inMesh, Vec3& outLo, Vec3& outHi) {
  outLo = {1e30f, 1e30f, 1e30f};
  outHi = {-1e30f, -1e30f, -1e30f};
  for (const Vec3& p : inMesh.positions) {
    outLo = {std::min(outLo.x, p.x), std::min(outLo.y, p.y), std::min(outLo.z, p.z)};
    outHi = {std::max(outHi.x, p.x), std::max(outHi.y, p.y), std::max(outHi.z, p.z)};
  }
}

}  // namespace sph
