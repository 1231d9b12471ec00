// DistanceTable: a wall term as a function of a particle's distance d to the wall, tabulated once on
// [0, h] and read by linear interpolation (the density's kernel fraction, adhesion's pull, the
// viscosity's no-slip term); and the two integrals over the solid half-space behind a wall that such
// terms come from, for a radial kernel f acting between lo and h.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

namespace sph {

class DistanceTable {
 public:
  static constexpr int kSamples = 256;

  DistanceTable() = default;
  /// g(d) at d = h k / kSamples, k = 0..kSamples.
  DistanceTable(float inH, std::vector<float> inSamples) : m_h(inH), m_t(std::move(inSamples)) {}
  /// Samples inG(d) [double -> double].
  template <class Fn>
  static DistanceTable sample(float inH, const Fn& inG) {
    std::vector<float> t(kSamples + 1);
    const double step = double(inH) / kSamples;
    for (int k = 0; k <= kSamples; ++k) t[k] = static_cast<float>(inG(k * step));
    return DistanceTable(inH, std::move(t));
  }

  /// g(d), clamped at d = 0 below; 0 from d = h on and for a NaN distance (a non-finite particle).
  float at(float inD) const {
    if (m_t.empty() || !(inD < m_h)) return 0.0f;
    const float u = std::clamp(inD / m_h, 0.0f, 1.0f) * kSamples;
    const int i = std::min(static_cast<int>(u), kSamples - 1);
    const float f = u - float(i);
    return m_t[i] + (m_t[i + 1] - m_t[i]) * f;
  }
  const std::vector<float>& samples() const { return m_t; }

 private:
  float m_h = 1.0f;
  std::vector<float> m_t;
};

/// int_lo^hi g(r) dr by the midpoint rule on 400 intervals.
template <class Fn>
double integrateRadius(double inLo, double inHi, const Fn& inG) {
  constexpr int kSteps = 400;
  double sum = 0.0;
  for (int k = 0; k < kSteps; ++k) sum += inG(inLo + (inHi - inLo) * (k + 0.5) / kSteps) * (inHi - inLo) / kSteps;
  return sum;
}

/// int over the solid half-space at distance d of f(|y|) dy = 2 pi int_max(lo, d)^h f(r) r (r - d) dr
/// (the cap of the sphere of radius r beyond the plane has area 2 pi r (r - d)).
template <class Fn>
double halfSpaceVolume(double inD, double inLo, double inH, const Fn& inF) {
  return 2.0 * std::numbers::pi *
         integrateRadius(std::max(inLo, inD), inH, [&](double inR) { return inF(inR) * inR * (inR - inD); });
}

/// Its component along the wall's normal, int f(|y|) y_n / |y| dy = pi int_max(lo, d)^h f(r) r^2
/// (1 - d^2 / r^2) dr: the pull of the half-space through a radial force kernel f.
template <class Fn>
double halfSpacePull(double inD, double inLo, double inH, const Fn& inF) {
  return std::numbers::pi * integrateRadius(std::max(inLo, inD), inH, [&](double inR) {
           return inF(inR) * inR * inR * (1.0 - inD * inD / (inR * inR));
         });
}

}  // namespace sph
