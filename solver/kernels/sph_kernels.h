// SPH smoothing kernels, written once against the batch type F (Float1 or FloatX), with every constant
// derived from the support radius h at construction (no static state: two worlds, two kernels).
//
//   CubicSpline  Monaghan 1992 cubic B-spline, support h (the SPlisHSPlasH/Koschier et al. 2019 form,
//                eq. (4) of the tutorial with q = r / h):  W = k (6q^3 - 6q^2 + 1) for q <= 1/2,
//                2k (1 - q)^3 for q <= 1, k = 8 / (pi h^3).
//   WendlandC2   Wendland 1995 C2 in 3D, support h:  W = 21 / (2 pi h^3) (1 - q)^4 (1 + 4q).
//   Viscosity Laplacian of Mueller et al. 2003, eq. (22): lap W = 45 / (pi h^6) (h - r).
//
// gradScale(r) returns dW/dr / r, so grad W(x_ij) = gradScale * x_ij: one value per pair. Near r = 0 both
// kernels have dW/dr ~ r, and the branch used there does not touch 1/r, so the ratio stays finite.
// (Measured: computing r and 1/r with rsqrt14 + a Newton step instead of sqrt and a divide made the
// 100k step 16.6 -> 19.3 ms on Zen 4, so the passes use sqrt.)
#pragma once

#include <numbers>

#include "simd/wide.h"
#include "sph/enums.h"

namespace sph {

/// Monaghan's cubic spline with support radius h.
struct CubicSpline {
  float h, invH, k, l, w0;
  explicit CubicSpline(float inH)
      : h(inH),
        invH(1.0f / inH),
        k(8.0f / (std::numbers::pi_v<float> * inH * inH * inH)),
        l(48.0f / (std::numbers::pi_v<float> * inH * inH * inH)),
        w0(k) {}

  /// W(r), zero outside r >= h (the caller masks r >= h anyway).
  template <class F>
  F w(F inR) const {
    const F q = inR * F(invH);
    const F oneMinusQ = simd::max(F(1.0f) - q, F(0.0f));
    const F inner = simd::fma(F(6.0f * k) * q * q, q - F(1.0f), F(k));
    const F outer = F(2.0f * k) * oneMinusQ * oneMinusQ * oneMinusQ;
    return simd::select(q <= F(0.5f), inner, outer);
  }
  /// (dW/dr) / r, given r and 1 / r.
  template <class F>
  F gradScale(F inR, F inInvR) const {
    const F q = inR * F(invH);
    const F oneMinusQ = simd::max(F(1.0f) - q, F(0.0f));
    // dW/dq = l q (3q - 2) inside, -l (1 - q)^2 outside; dW/dr = dW/dq / h; divide by r = q h.
    const F inner = F(l * invH * invH) * (F(3.0f) * q - F(2.0f));
    const F outer = F(-l * invH) * oneMinusQ * oneMinusQ * inInvR;
    return simd::select(q <= F(0.5f), inner, outer);
  }
  /// (dW/dr) / r.
  template <class F>
  F gradScale(F inR) const {
    return gradScale(inR, F(1.0f) / simd::max(inR, F(1e-30f)));
  }
  /// dW/dr (no division: what turns a listed m_j grad W_ij back into m_j x_ij / r).
  template <class F>
  F dwdr(F inR) const {
    const F q = inR * F(invH);
    const F oneMinusQ = simd::max(F(1.0f) - q, F(0.0f));
    const F inner = F(l * invH) * q * (F(3.0f) * q - F(2.0f));
    const F outer = F(-l * invH) * oneMinusQ * oneMinusQ;
    return simd::select(q <= F(0.5f), inner, outer);
  }
};

/// Wendland C2 with support radius h.
struct WendlandC2 {
  float h, invH, k, w0;
  explicit WendlandC2(float inH)
      : h(inH), invH(1.0f / inH), k(21.0f / (2.0f * std::numbers::pi_v<float> * inH * inH * inH)), w0(k) {}

  template <class F>
  F w(F inR) const {
    const F q = inR * F(invH);
    const F a = simd::max(F(1.0f) - q, F(0.0f));
    const F a2 = a * a;
    return F(k) * a2 * a2 * (F(1.0f) + F(4.0f) * q);
  }
  template <class F>
  F gradScale(F inR, F) const {
    return gradScale(inR);
  }
  template <class F>
  F gradScale(F inR) const {
    // dW/dq = -20 k q (1 - q)^3; dW/dr / r = -20 k (1 - q)^3 / h^2.
    const F q = inR * F(invH);
    const F a = simd::max(F(1.0f) - q, F(0.0f));
    return F(-20.0f * k * invH * invH) * a * a * a;
  }
  template <class F>
  F dwdr(F inR) const {
    const F q = inR * F(invH);
    const F a = simd::max(F(1.0f) - q, F(0.0f));
    return F(-20.0f * k * invH) * q * a * a * a;
  }
};

/// Calls inFn with the scene's kernel as a type (CubicSpline or WendlandC2 of support inH): the one place
/// where the runtime choice becomes the template argument every pass is compiled for.
template <class Fn>
decltype(auto) withKernel(KernelType inKernel, float inH, Fn&& inFn) {
  if (inKernel == KernelType::CubicSpline) return inFn(CubicSpline(inH));
  return inFn(WendlandC2(inH));
}

/// W(r) of a scene's kernel, one value at a time: for set-up tables (the wall table, the lattice sum),
/// not for the passes, which take the kernel as a type.
inline float kernelValue(KernelType inKernel, float inH, float inR) {
  return withKernel(inKernel, inH, [&](const auto& inK) { return inK.w(simd::Float1(inR)).v; });
}

/// Mueller 2003 viscosity kernel Laplacian, eq. (22).
struct ViscosityLaplacian {
  float h, c;
  explicit ViscosityLaplacian(float inH) : h(inH), c(45.0f / (std::numbers::pi_v<float> * inH * inH * inH * inH * inH * inH)) {}
  template <class F>
  F lap(F inR) const {
    return F(c) * simd::max(F(h) - inR, F(0.0f));
  }
};

}  // namespace sph
