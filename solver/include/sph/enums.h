// The scene's choices as small enums, in one header of their own so that the scene description and the
// library's internals name the same types without the public headers reaching into the internals.
#pragma once

#include <cstdint>

namespace sph {

/// Pressure solver.
enum class SolverType : uint8_t { Wcsph, Dfsph };

/// Smoothing kernel (solver/kernels/sph_kernels.h has their formulas).
enum class KernelType : uint8_t { CubicSpline, WendlandC2 };

/// Neighbour search variant. Exact is the default and the only correct one.
enum class NeighborMode : uint8_t {
  Exact,         ///< all 27 cells around the particle's cell: every particle within the radius
  SameCellOnly,  ///< only the particle's own cell: misses most neighbours, kept to measure what that costs
};

/// A scene-specific measurement written as a column of stats.csv (solver/probes/probes.h).
enum class ProbeType : uint8_t {
  SurgeFront,    ///< the dam break's front: the fluid's largest x minus the first block's min x [m]
  ColumnHeight,  ///< the dam break's residual column: the fluid's top within 2 s of the first block's min-x
                 ///< side, above its min z [m]
};

/// Collider kinds.
enum class ColliderType : uint8_t { Plane, Sphere, OpenBox, Mesh };

}  // namespace sph
