// Icosphere subdivision with shared midpoints (a map keyed by the edge's vertex pair).
#include "spheres/icosphere.h"

#include <algorithm>
#include <map>

namespace sph::gl {

Icosphere makeIcosphere(int inLevel) {
  const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
  Icosphere s;
  s.positions = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : s.positions) p = glm::normalize(p);
  s.indices = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4, 11, 10, 2, 10, 7, 6, 7, 1, 8,
               3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8, 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
  for (int level = 0; level < std::clamp(inLevel, 0, 6); ++level) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      s.positions.push_back(glm::normalize(s.positions[a] + s.positions[b]));
      const uint32_t id = static_cast<uint32_t>(s.positions.size() - 1);
      mid.emplace(key, id);
      return id;
    };
    std::vector<uint32_t> next;
    next.reserve(s.indices.size() * 4);
    for (std::size_t i = 0; i < s.indices.size(); i += 3) {
      const uint32_t a = s.indices[i], b = s.indices[i + 1], c = s.indices[i + 2];
      const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      next.insert(next.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    s.indices.swap(next);
  }
  return s;
}

}  // namespace sph::gl
