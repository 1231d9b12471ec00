// Surface tension (Akinci, Akinci & Teschner 2013, "Versatile surface tension and adhesion for SPH
// fluids", ACM TOG 32(6) 182): a cohesion force between fluid particles plus a curvature force that
// evens out the neighbours' normals, both with the density correction K_ij = 2 rho0 / (rho_i + rho_j)
// of their eq. (4):
//
//   a_i = -gamma sum_j K_ij [ m_j C(|x_ij|) x_ij / |x_ij|  +  (n_i - n_j) ],   n_i = h sum_j V_j grad W_ij
//
// with their cohesion spline C (eq. 2; attractive for h/2 < r < h, mildly repulsive near r = 0, so
// particles neither cluster nor tear). Fluid neighbours only: a wall pulls through the adhesion effect.
//
// gamma from sigma [N/m]. Kirkwood & Buff's mechanical surface tension of a pair force f(r) in a fluid of
// number density n, sigma = (pi / 8) n^2 int r^4 f(r) dr, gives for the cohesion term alone
// sigma = Lambda_KB gamma rho0^2 h^2 with Lambda_KB = 4 int q^4 C~(q) dq = 0.00298 (C~: C h^3 / (32/pi)).
// The lattice is not the uniform fluid that estimate assumes and the curvature term adds its share: the
// factor used, kLambda = 0.0126 (4.2 Lambda_KB), is the one at which a drop of 8 particles' radius keeps
// Rayleigh's mode-2 period omega^2 = 8 sigma / (rho R^3) (tests/surface_tension_test.cpp: 6 and 8 mm drops at
// 0.75 and 1 mm, sigma 0.03 and 0.065, within 6 %; the measure itself moves by some 5 % with the
// particles' noise). The model's sigma grows with R / s: a drop of 12 particles' radius has a period
// about 14 % shorter (PROFILING.md, known limits).
//
// Every particle takes both terms, deep ones included: their sums cancel only on average, and leaving
// them out (a cut at |n| < 0.08) lengthened the 8 mm drop's period by 12 % per cell of particles and by
// 31 % per particle.
//
// The step limit is Brackbill, Kothe & Zemach 1992's capillary-wave condition,
// dt <= sqrt(rho s^3 / (2 pi sigma)).
#pragma once

#include <vector>

#include "effects/effect.h"
#include "simd/wide.h"

namespace sph {

class SurfaceTensionAkinci2013 final : public Effect {
 public:
  /// sigma / (gamma rho0^2 h^2), measured (see above).
  static constexpr float kLambda = 0.0126f;

  SurfaceTensionAkinci2013(float inSigma, const EffectSetup& inSetup);
  const char* type() const override { return "surface_tension"; }
  EffectStage stage() const override { return EffectStage::Forces; }
  EffectNeeds needs() const override { return {.pairDistances = true}; }
  void apply(const EffectContext& inCtx) override;
  float maxTimeStep(float) const override;

  /// Akinci 2013 eq. (2) in q = r / h without its factor 32 / (pi h^3): (1-q)^3 q^3 for q > 1/2, else
  /// 2 (1-q)^3 q^3 - 1/64 (attractive from h/2 to h, mildly repulsive near 0).
  template <class F>
  static F cohesionShape(F inQ) {
    const F a = F(1.0f) - inQ;
    const F b = a * a * a * inQ * inQ * inQ;
    return simd::select(inQ > F(0.5f), b, F(2.0f) * b - F(1.0f / 64.0f));
  }

  /// Akinci's gamma [m^4 / (kg s^2)] for this scene (the adhesion effect scales its own pull by it).
  float gamma() const { return m_gamma; }
  float sigma() const { return m_sigma; }

 private:
  template <class K>
  void normals(const EffectContext& inCtx, const K& inK);
  void forces(const EffectContext& inCtx);
  /// The normals over the step's pair list (positions unchanged since the density pass built it), and
  /// the force walk's records.
  void listedNormals(const EffectContext& inCtx, const PairList& inList);
  /// The forces over the same pairs, at the list's distances.
  template <class K>
  void listedForces(const EffectContext& inCtx, const PairList& inList, const K& inK);

  float m_sigma, m_gamma, m_rho0, m_spacing;
  ParticleStore& m_store;
  ColumnId m_n[3];
  std::vector<float> m_normalRho;  ///< per particle (nx, ny, nz, rho), for the listed force walk
};

}  // namespace sph
