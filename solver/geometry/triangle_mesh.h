// Triangle meshes: the soup an STL file holds, and the welded, indexed form with smooth normals that
// renderers and (later) distance-field colliders use.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sph/math.h"

namespace sph {

/// Independent triangles, as in STL: 3 vertices each.
struct TriangleSoup {
  std::vector<Vec3> vertices;  ///< 3 per triangle
};

/// Shared vertices, indices and area-weighted vertex normals.
struct IndexedMesh {
  std::vector<Vec3> positions, normals;
  std::vector<uint32_t> indices;  ///< 3 per triangle
  uint32_t triangles() const { return static_cast<uint32_t>(indices.size() / 3); }
};

/// Welds vertices that are exactly equal, and computes smooth normals.
IndexedMesh weld(const TriangleSoup& inSoup);
/// Edges used by exactly two triangles everywhere (a closed surface).
bool isWatertight(const IndexedMesh& inMesh);
/// Axis-aligned bounds of a mesh.
void bounds(const IndexedMesh& inMesh, Vec3& outLo, Vec3& outHi);

}  // namespace sph
