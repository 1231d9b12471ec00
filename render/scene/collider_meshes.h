// Triangle meshes for the analytic colliders, so the viewer and frames show the walls: a plane as a large
// square, a sphere as an icosphere, an open box as its floor and four walls.
#pragma once

#include <vector>

#include "colliders/collider.h"
#include "geometry/triangle_mesh.h"

namespace sph::gl {

/// One mesh per primitive; planes are squares of half-size inPlaneExtent around the point.
std::vector<IndexedMesh> colliderMeshes(const std::vector<Primitive>& inPrims, float inPlaneExtent);
/// A closed axis-aligned box (12 triangles, flat normals).
IndexedMesh boxMesh(Vec3 inLo, Vec3 inHi);

}  // namespace sph::gl
