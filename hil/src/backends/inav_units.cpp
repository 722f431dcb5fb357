#include "neatpilot/hil/backends/inav_units.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "neatpilot/sim/units.hpp"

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
  return inavAttitudeDecideg(sim::eulerFromQuat(q));
}

std::array<std::int16_t, 3> inavAttitudeDecideg(const sim::EulerZyx& e) {
  const double k = 1800.0 / sim::kPi;
  const double heading = sim::headingFromEnuYaw(e.yaw_rad) * k;
  return {saturateI16(e.roll_rad * k), saturateI16(e.pitch_rad * k),
          static_cast<std::int16_t>(static_cast<int>(std::nearbyint(heading)) % 3600)};
}

std::array<std::int16_t, 3> inavMagBody(const sim::Quat& q) {
  constexpr double kScale = 16000;
  const sim::Vec3 north_body = q.conjugate() * sim::Vec3(0, 1, 0);
  return {saturateI16(north_body.x() * kScale), saturateI16(north_body.y() * kScale),
          saturateI16(north_body.z() * kScale)};
}

std::uint32_t isaPressurePa(double altitude_m) {
  const double p = sim::isa::pressurePa(altitude_m);
  return static_cast<std::uint32_t>(std::nearbyint(std::max(p, 0.0)));
}

std::uint32_t IsaPressureTracker::pressurePa(double altitude_m) {
  using sim::isa::kExponent;
  constexpr double kLapse = sim::isa::kLapsePerM;
  if (anchor_pa_ < 0 || std::abs(altitude_m - anchor_m_) > 0.5) {
    const double base = 1.0 - kLapse * altitude_m;
    if (base <= 0) return 0;
    anchor_m_ = altitude_m;
    anchor_pa_ = sim::isa::kSeaLevelPa * std::pow(base, kExponent);
    slope_pa_per_m_ = -kExponent * kLapse * anchor_pa_ / base;
  }
  const double p = anchor_pa_ + slope_pa_per_m_ * (altitude_m - anchor_m_);
  return static_cast<std::uint32_t>(std::nearbyint(std::max(p, 0.0)));
}

namespace {
constexpr double kEarthRadiusM = 6371000.0;
constexpr double kMetresPerE7Degree = kEarthRadiusM * sim::kPi / 180.0 * 1e-7;
}  // namespace

void inavGpsFields(const sim::Vec3& p, const sim::Vec3& v, msp::SimulatorRequest& req) {
  req.gps_fix_type = 2;  // 3D
  req.gps_num_sat = 12;
  // near 0 N 0 E a degree of longitude and of latitude are the same length
  req.gps_lat_e7 = static_cast<std::int32_t>(std::lround(p.y() / kMetresPerE7Degree));
  req.gps_lon_e7 = static_cast<std::int32_t>(std::lround(p.x() / kMetresPerE7Degree));
  req.gps_alt_cm = static_cast<std::int32_t>(std::lround(p.z() * 100));
  req.gps_vel_ned_cmps = {saturateI16(v.y() * 100), saturateI16(v.x() * 100),
                          saturateI16(-v.z() * 100)};
  // speeds are far from overflowing a square: sqrt, not the slower hypot
  req.gps_ground_speed_cmps = saturateI16(std::sqrt(v.x() * v.x() + v.y() * v.y()) * 100);
  const double course = std::atan2(v.x(), v.y()) * 1800.0 / sim::kPi;  // clockwise from north
  req.gps_ground_course_decideg =
      static_cast<std::int16_t>(static_cast<int>(std::lround(course + 3600)) % 3600);
  req.flags |= msp::sim_flag::kHasNewGpsData;
}

sim::Vec3 enuFromInavGps(const msp::SimulatorRequest& req) {
  return {req.gps_lon_e7 * kMetresPerE7Degree, req.gps_lat_e7 * kMetresPerE7Degree,
          req.gps_alt_cm / 100.0};
}

sim::Vec3 enuVelocityFromInavGps(const msp::SimulatorRequest& req) {
  const auto& ned = req.gps_vel_ned_cmps;
  return {ned[1] / 100.0, ned[0] / 100.0, -ned[2] / 100.0};
}

}  // namespace hil
