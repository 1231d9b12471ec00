// The lattice measures of a free surface (see free_surface.h).
#include "effects/free_surface.h"

#include <cmath>
#include <vector>

#include "colliders/collider.h"
#include "kernels/lattice_sum.h"
#include "kernels/sph_kernels.h"

namespace sph {

double surfaceKappa(KernelType inKernel, float inH, float inS) {
  const int reach = static_cast<int>(std::ceil(inH / inS)) + 1, layers = reach + 1;
  const double lattice = latticeSum(inKernel, inH, inS), m = double(inS) * inS * inS / lattice;  // rho0 = 1
  auto forNeighbours = [&](int inK, auto&& inFn) {
    const double zk = -(inK + 0.5) * inS;
    for (int l = 0; l < layers + reach; ++l)
      for (int a = -reach; a <= reach; ++a)
        for (int b = -reach; b <= reach; ++b) {
          const double dx = a * double(inS), dy = b * double(inS), dz = zk + (l + 0.5) * inS;
          const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
          if (r < inH) inFn(l, r, dz);
        }
  };
  std::vector<double> rho(layers + reach, 0.0);
  for (int k = 0; k < layers + reach; ++k)
    forNeighbours(k, [&](int, double inR, double) { rho[k] += m * kernelValue(inKernel, inH, float(inR)); });
  double kappa = 0.0;
  for (int k = 0; k < layers; ++k) {
    double gz = 0.0;
    forNeighbours(k, [&](int inL, double inR, double inDz) {
      const float gs = withKernel(inKernel, inH, [&](const auto& inW) { return inW.gradScale(simd::Float1(float(inR))).v; });
      if (inR > 0.0) gz += (m / rho[inL]) * gs * inDz;
    });
    kappa += (m / rho[k]) * std::abs(gz);
  }
  return kappa / (double(inS) * inS);
}

double wallKappa(KernelType inKernel, float inH, float inS) {
  const WallKernelTable table(inKernel, inH, inS);
  const double v = double(inS) * inS * inS / latticeSum(inKernel, inH, inS);
  double kappa = 0.0;
  for (double d = 0.5 * inS; d < inH; d += inS) kappa += v * std::abs(table.dphi(float(d)));
  return kappa / (double(inS) * inS);
}

}  // namespace sph
