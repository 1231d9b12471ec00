// The limits a scene must keep, in one place for the loader (which reports them against the JSON path)
// and World::create (which checks scenes built in code): how many particles any way of making them may
// make, the Tait exponent, an emitter's layer and exit speed, a scene's name.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <sstream>
#include <string>

namespace sph {

/// Most particles a scene may create: 50 M particles take about 5 GiB of columns.
inline constexpr uint64_t kMaxParticles = 50'000'000;

/// The Tait exponent is an integer in [kMinGamma, kMaxGamma] (Becker & Teschner 2007 use 7): the
/// equation of state raises rho / rho0 to it by repeated multiplication.
inline constexpr int kMinGamma = 1, kMaxGamma = 7;
inline bool isValidGamma(float inGamma) {
  return inGamma >= float(kMinGamma) && inGamma <= float(kMaxGamma) && inGamma == std::floor(inGamma);
}

/// Emitters: particles in a disc's layer (the emitter holds the layer's lattice points, built before any
/// step), and the exit speed flow / area that the step must resolve (a tea pour's stream runs at ~1 m/s).
inline constexpr double kMaxEmitterLayer = 1'000'000;
inline constexpr double kMaxExitSpeed = 100.0;

/// A number as a message shows it (4 significant digits).
inline std::string limitText(double inV) {
  std::ostringstream s;
  s.precision(4);
  s << inV;
  return s.str();
}

/// What is wrong with an emitter of disc radius inRadius, full flow inRate [m^3/s] and volume inVolume
/// [m^3] at particle spacing inSpacing, or an empty string; each message names the fix. Checked by the
/// loader (against the JSON path) and by World::create, before anything is allocated.
inline std::string emitterProblem(double inRadius, double inRate, double inVolume, double inSpacing) {
  const double area = std::numbers::pi * inRadius * inRadius;
  const double layer = area / (inSpacing * inSpacing);
  if (!(layer <= kMaxEmitterLayer))
    return "radius " + limitText(inRadius) + " m makes a layer of about " + limitText(layer) + " particles at spacing " +
           limitText(inSpacing) + " m (limit " + limitText(kMaxEmitterLayer) + "); shrink the radius or raise /fluid/spacing";
  const double speed = inRate / area;
  if (!(speed <= kMaxExitSpeed))
    return "rate " + limitText(inRate) + " m^3/s through a disc of radius " + limitText(inRadius) + " m leaves at " +
           limitText(speed) + " m/s (limit " + limitText(kMaxExitSpeed) + "); lower the rate or widen the disc";
  const double particles = inVolume / (inSpacing * inSpacing * inSpacing);
  if (!(particles <= double(kMaxParticles)))
    return "volume " + limitText(inVolume) + " m^3 is about " + limitText(particles) + " particles (limit " +
           limitText(double(kMaxParticles)) + "); lower the volume or raise /fluid/spacing";
  return {};
}

/// A scene's name becomes the default output folder out/<name>: letters, digits, '_', '-' and '.', not
/// starting with '.', at most 100 characters.
inline bool isValidSceneName(const std::string& inName) {
  if (inName.empty() || inName.size() > 100 || inName[0] == '.') return false;
  for (char c : inName)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.'))
      return false;
  return true;
}

}  // namespace sph
