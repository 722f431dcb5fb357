// Physical constants and unit conversions: the one definition of each, used by every module
// above sim. Everything is SI; firmware units are converted at each backend's boundary.
#pragma once

#include <cmath>

namespace sim {

inline constexpr double kStandardGravity = 9.80665;  // m/s^2
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;

/// The International Standard Atmosphere's troposphere, p = p0 (1 - L h)^n: what barometers
/// read and what INAV and Betaflight turn back into altitude.
namespace isa {
inline constexpr double kSeaLevelPa = 101325.0;
inline constexpr double kLapsePerM = 2.25577e-5;
inline constexpr double kExponent = 5.25588;

inline double pressurePa(double altitude_m) {
  return kSeaLevelPa * std::pow(1.0 - kLapsePerM * altitude_m, kExponent);
}
inline double altitudeM(double pressure_pa) {
  return (1.0 - std::pow(pressure_pa / kSeaLevelPa, 1.0 / kExponent)) / kLapsePerM;
}
}  // namespace isa

}  // namespace sim
