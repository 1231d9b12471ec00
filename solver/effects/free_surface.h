// The free surface as the kernel sees it: how much of a lattice's colour gradient a flat surface holds, per
// unit area, so that V_i |grad c_i| / kappa is particle i's share of the surface's area with no particle
// classified (heat's exchange with the air, surface tension's Laplace force).
#pragma once

#include "sph/enums.h"

namespace sph {

/// kappa_air: sum over the layers of a flat lattice surface of V_k |sum_j V_j grad W_kj|, per unit area [1/m].
double surfaceKappa(KernelType inKernel, float inH, float inS);
/// kappa_wall: sum over the layers before a flat wall of V |Phi'(d_k)|, per unit area [1/m].
double wallKappa(KernelType inKernel, float inH, float inS);

}  // namespace sph
