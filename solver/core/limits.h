// The limits a scene must keep, in one place for the loader (which reports them against the JSON path)
// and World::create (which checks scenes built in code).
#pragma once

#include <cmath>
#include <cstdint>

namespace sph {

/// Most particles a scene may create: 50 M particles take about 5 GiB of columns.
inline constexpr uint64_t kMaxParticles = 50'000'000;

/// The Tait exponent is an integer in [kMinGamma, kMaxGamma] (Becker & Teschner 2007 use 7): the
/// equation of state raises rho / rho0 to it by repeated multiplication.
inline constexpr int kMinGamma = 1, kMaxGamma = 7;
inline bool isValidGamma(float inGamma) {
  return inGamma >= float(kMinGamma) && inGamma <= float(kMaxGamma) && inGamma == std::floor(inGamma);
}

}  // namespace sph
