// Moist air: the properties that heat and steam share, so the vapour the tea loses and the vapour the air
// carries follow one set of formulas. Temperatures in degrees Celsius, everything else SI.
#pragma once

#include <algorithm>
#include <cmath>

namespace sph::moist_air {

inline constexpr float kWaterMolarMass = 0.018015f;  ///< [kg/mol]
inline constexpr float kGasConstant = 8.314462f;     ///< [J/(mol K)]
inline constexpr float kKelvin = 273.15f;
inline constexpr float kAirDensity = 1.204f;         ///< dry air at 20 deg C, 1 atm [kg/m^3]
inline constexpr float kAirHeatCapacity = 1006.0f;   ///< c_p of air [J/(kg K)]
/// Lewis number of water vapour in air, alpha / D (Incropera & DeWitt, "Fundamentals of Heat and Mass
/// Transfer", 6th ed., sec. 6.7.2: about 0.86 at room temperature).
inline constexpr float kLewis = 0.86f;

/// Saturation vapour pressure over water [Pa]: the Magnus form with the coefficients of Alduchov &
/// Eskridge 1996 ("Improved Magnus form approximation of saturation vapor pressure", J. Appl. Meteor. 35,
/// eq. 21), within 0.4 % from -40 to 50 deg C and 2 % at 85 deg C (58.8 against 57.8 kPa).
inline float saturationPressure(float inT) { return 610.94f * std::exp(17.625f * inT / (inT + 243.04f)); }

/// Density of water vapour at partial pressure p and temperature T (ideal gas) [kg/m^3].
inline float vapourDensity(float inP, float inT) { return inP * kWaterMolarMass / (kGasConstant * (inT + kKelvin)); }

/// Saturation vapour density [kg/m^3]: 0.0173 at 20 deg C, 0.354 at 85.
inline float saturationDensity(float inT) { return vapourDensity(saturationPressure(inT), inT); }

/// Latent heat of vaporisation [J/kg], linear between 2.501e6 at 0 and 2.265e6 at 100 deg C (steam tables:
/// 2.257e6 at 100).
inline float latentHeat(float inT) { return 2.501e6f - 2361.0f * std::clamp(inT, -40.0f, 100.0f); }

/// Mass transfer coefficient [m/s] from a heat transfer coefficient h [W/(m^2 K)] by the Chilton-Colburn
/// analogy, h_m = h / (rho_a c_p Le^(2/3)) (Incropera & DeWitt eq. 6.92): the same boundary layer that
/// carries the heat away carries the vapour.
inline float massTransferCoefficient(float inH) { return inH / (kAirDensity * kAirHeatCapacity * std::pow(kLewis, 2.0f / 3.0f)); }

}  // namespace sph::moist_air
