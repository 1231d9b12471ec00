// Collider geometry as triangle meshes.
#include "scene/collider_meshes.h"

#include <cmath>

#include "spheres/icosphere.h"

namespace sph::gl {

IndexedMesh boxMesh(Vec3 inLo, Vec3 inHi) {
  // 6 faces x 4 unshared vertices, so normals stay flat.
  IndexedMesh m;
  const Vec3 c[8] = {{inLo.x, inLo.y, inLo.z}, {inHi.x, inLo.y, inLo.z}, {inHi.x, inHi.y, inLo.z},
                     {inLo.x, inHi.y, inLo.z}, {inLo.x, inLo.y, inHi.z}, {inHi.x, inLo.y, inHi.z},
                     {inHi.x, inHi.y, inHi.z}, {inLo.x, inHi.y, inHi.z}};
  const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {3, 0, 4, 7}};
  const Vec3 normals[6] = {{0, 0, -1}, {0, 0, 1}, {0, -1, 0}, {0, 1, 0}, {1, 0, 0}, {-1, 0, 0}};
  for (int f = 0; f < 6; ++f) {
    const uint32_t base = static_cast<uint32_t>(m.positions.size());
    for (int k = 0; k < 4; ++k) {
      m.positions.push_back(c[faces[f][k]]);
      m.normals.push_back(normals[f]);
    }
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
  }
  return m;
}

std::vector<IndexedMesh> colliderMeshes(const std::vector<Primitive>& inPrims, float inPlaneExtent) {
  std::vector<IndexedMesh> out;
  for (const Primitive& p : inPrims) {
    switch (p.kind) {
      case Primitive::Kind::HalfSpace: {
        const Vec3 n = p.planeNormal;
        const Vec3 t0 = normalize(std::abs(n.z) < 0.9f ? Vec3{-n.y, n.x, 0} : Vec3{1, 0, 0} - n * n.x);
        const Vec3 t1{n.y * t0.z - n.z * t0.y, n.z * t0.x - n.x * t0.z, n.x * t0.y - n.y * t0.x};
        IndexedMesh m;
        const float e = inPlaneExtent;
        for (float s : {-1.0f, 1.0f})
          for (float t : {-1.0f, 1.0f}) {
            m.positions.push_back(p.planePoint + t0 * (s * e) + t1 * (t * e));
            m.normals.push_back(n);
          }
        m.indices = {0, 1, 3, 0, 3, 2};
        out.push_back(m);
        break;
      }
      case Primitive::Kind::Mesh:
        out.push_back(*p.surface);  // in its own frame: the renderer places it with its pose each frame
        break;
      case Primitive::Kind::Ball: {
        const Icosphere ico = makeIcosphere(4);
        IndexedMesh m;
        for (const glm::vec3& v : ico.positions) {
          m.positions.push_back(p.ballCentre + Vec3{v.x, v.y, v.z} * p.ballRadius);
          m.normals.push_back({v.x, v.y, v.z});
        }
        m.indices = ico.indices;
        out.push_back(m);
        break;
      }
      case Primitive::Kind::OpenBox: {
        const Vec3 lo = p.boxMin, hi = p.boxMax;
        const float t = p.boxWall;
        IndexedMesh all;
        auto append = [&](const IndexedMesh& inM) {
          const uint32_t base = static_cast<uint32_t>(all.positions.size());
          all.positions.insert(all.positions.end(), inM.positions.begin(), inM.positions.end());
          all.normals.insert(all.normals.end(), inM.normals.begin(), inM.normals.end());
          for (uint32_t i : inM.indices) all.indices.push_back(base + i);
        };
        append(boxMesh({lo.x - t, lo.y - t, lo.z - t}, {hi.x + t, hi.y + t, lo.z}));
        append(boxMesh({lo.x - t, lo.y - t, lo.z}, {lo.x, hi.y + t, hi.z}));
        append(boxMesh({hi.x, lo.y - t, lo.z}, {hi.x + t, hi.y + t, hi.z}));
        append(boxMesh({lo.x, lo.y - t, lo.z}, {hi.x, lo.y, hi.z}));
        append(boxMesh({lo.x, hi.y, lo.z}, {hi.x, hi.y + t, hi.z}));
        out.push_back(all);
        break;
      }
    }
  }
  return out;
}

}  // namespace sph::gl
