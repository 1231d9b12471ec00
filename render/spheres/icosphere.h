// Icosphere: the unit sphere as a subdivided icosahedron (level 0 = 20 triangles, each level x4).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace sph::gl {

/// Indexed unit-sphere mesh; positions are also the normals.
struct Icosphere {
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;
};

/// Builds an icosphere with inLevel subdivisions (0..6).
Icosphere makeIcosphere(int inLevel);

}  // namespace sph::gl
