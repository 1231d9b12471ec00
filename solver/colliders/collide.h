// collide: the contacts between the particles and the solids, after each step's position update. Every
// particle centre ends the step at least the particle radius s/2 outside every solid (the rest distance of
// the first layer, where the wall term matches the lattice); a particle whose step took it into or
// through a wall (a mesh's shell, a box's wall, a ball) is first moved back along its path; the normal velocity is reflected and damped
// (restitution) and the tangential one reduced (friction), relative to a moving solid's own velocity.
#pragma once

#include <cstdint>
#include <vector>

#include "colliders/collider.h"
#include "core/parallel.h"
#include "passes/fluid_view.h"

namespace sph {

/// Counts of what collide() did.
struct CollideResult {
  uint32_t projected = 0;  ///< particles moved out of a solid
  uint32_t nonFinite = 0;  ///< particles with a non-finite position or velocity (counted, left as they are)
  uint32_t crossed = 0;    ///< of those, particles whose step passed through a whole solid (put back before it)
  uint32_t untracked = 0;  ///< particles that moved farther than collide follows (64 radii): may have crossed a wall
};

/// Keeps every particle centre at least inRadius (the particle radius, s / 2) outside every solid; a
/// particle that entered a solid during the step of inDt is first moved back along its path.
/// inClearance (or null): each particle's wall clearance where the step began (the density pass's), so
/// that a particle whose move of inDt |v| cannot have brought it within inRadius of a solid is skipped.
/// inSolidMove: how far any point of a solid moved since that clearance was measured (the moving bodies
/// are posed for the step's end before collide, so they are where the next step's density meets them).
CollideResult collide(const TaskPool& inPool, const std::vector<Primitive>& inPrims, float inRadius, float inDt,
                      const FluidView& ioV, const float* inClearance = nullptr, float inSolidMove = 0.0f);

}  // namespace sph
