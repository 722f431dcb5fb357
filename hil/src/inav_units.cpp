#include "neatpilot/hil/inav_units.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hil {

std::int16_t saturateI16(double v) {
  if (std::isnan(v)) return 0;
  const double r = std::nearbyint(v);
  return static_cast<std::int16_t>(std::clamp(r, double{std::numeric_limits<std::int16_t>::min()},
                                              double{std::numeric_limits<std::int16_t>::max()}));
}

std::array<std::int16_t, 3> inavAccMilliG(const sim::Vec3& f) {
  const double k = 1000.0 / sim::kStandardGravity;
  return {saturateI16(f.x() * k), saturateI16(f.y() * k), saturateI16(f.z() * k)};
}

std::array<std::int16_t, 3> inavGyroDpsX16(const sim::Vec3& w) {
  const double k = 16.0 * 180.0 / sim::kPi;
  return {saturateI16(w.x() * k), saturateI16(w.y() * k), saturateI16(w.z() * k)};
}

std::array<std::int16_t, 3> inavAttitudeDecideg(const sim::Quat& q) {
  const auto e = sim::eulerFromQuat(q);
  const double k = 1800.0 / sim::kPi;
  const double heading = sim::headingFromEnuYaw(e.yaw_rad) * k;
  return {saturateI16(e.roll_rad * k), saturateI16(e.pitch_rad * k),
          static_cast<std::int16_t>(static_cast<int>(std::nearbyint(heading)) % 3600)};
}

std::uint32_t isaPressurePa(double altitude_m) {
  const double p = 101325.0 * std::pow(1.0 - 2.25577e-5 * altitude_m, 5.25588);
  return static_cast<std::uint32_t>(std::nearbyint(std::max(p, 0.0)));
}

}  // namespace hil
