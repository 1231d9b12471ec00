// NearWalls: the wall pieces within h of one particle as the step's density pass found them. Positions do
// not move between that pass and the forces, so the effects that act through the walls (adhesion, the
// viscosity's no-slip walls) read these pieces instead of sampling every solid's field again: a mesh's
// sample near its surface (trilinear distance plus the blended normal) was a third of what they cost.
#pragma once

#include <cstdint>
#include <vector>

#include "colliders/collider.h"
#include "sph/math.h"

namespace sph {

struct NearWalls {
  /// Pieces kept per particle: a mesh or a plane gives one, so two cover fluid between two solids (a cup's
  /// floor over the table). An open box's corner gives up to three of its own: such a particle is marked
  /// kOverflow and its readers ask the solids themselves.
  static constexpr int kMax = 2;
  static constexpr uint8_t kOverflow = 0xff;
  uint8_t count = 0;         ///< pieces stored, or kOverflow
  uint8_t solid[kMax] = {};  ///< the solid (its collider's index, below 255) of each piece
  float d[kMax] = {};        ///< its distance, < h (negative: the particle is inside the solid)
  Vec3 n[kMax];              ///< its outward unit normal
};

/// Calls inFn(solid, d, n) for each wall piece within inH of the particle at inX: the kept pieces, or,
/// where they overflowed, the solids' own (Primitive::walls).
template <class Fn>
void forEachNearWall(const NearWalls& inNear, const std::vector<Primitive>& inPrims, Vec3 inX, float inH, Fn&& inFn) {
  if (inNear.count != NearWalls::kOverflow) {
    for (int k = 0; k < inNear.count; ++k) inFn(static_cast<std::size_t>(inNear.solid[k]), inNear.d[k], inNear.n[k]);
    return;
  }
  for (std::size_t b = 0; b < inPrims.size(); ++b) {
    float d[5];
    Vec3 n[5];
    const int count = inPrims[b].walls(inX.x, inX.y, inX.z, inH, d, n);
    for (int k = 0; k < count; ++k)
      if (d[k] < inH) inFn(b, d[k], n[k]);
  }
}

}  // namespace sph
