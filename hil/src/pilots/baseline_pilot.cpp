#include "neatpilot/hil/pilots/baseline_pilot.hpp"

#include <algorithm>
#include <cmath>

#include "neatpilot/hil/fc/flight_math.hpp"
#include "neatpilot/sim/units.hpp"

namespace hil {
namespace {

using sim::kRadToDeg;

// below this height the quad may still be on the ground (it rests at 0.1 m)
constexpr double kAirborneZ = 0.3;

}  // namespace

BaselinePilot::BaselinePilot(const VirtualFcConfig& fc, const sim::AirframeModel& model,
                             BaselineGains gains)
    : fc_(fc), hover_command_(model.hover_command), g_(gains) {}

void BaselinePilot::reset() {
  altitude_integral_ = 0;
  position_integral_.setZero();
  last_time_s_ = 0;
}

double BaselinePilot::stickForTilt(int axis, double angle_deg, double tilt_now_deg) const {
  const auto a = static_cast<std::size_t>(axis);
  if (fc_.mode == FlightMode::Acro) {
    const double rate_dps = fc_.level_p / 10.0 * (angle_deg - tilt_now_deg);
    return 1500.0 + 500.0 * deflectionForAcroRate(fc_, a, rate_dps);
  }
  return 1500.0 + 500.0 * deflectionForAngle(fc_, a, angle_deg);
}

Sticks BaselinePilot::act(const PilotInput& in) {
  const sim::SimState& s = *in.truth;
  const double dt = std::max(0.0, in.time_s - last_time_s_);
  last_time_s_ = in.time_s;
  const sim::Vec3 error = in.target_m - s.position_m;

  // altitude: a PID on height gives the vertical acceleration wanted
  altitude_integral_ = std::clamp(altitude_integral_ + error.z() * dt, -2.0, 2.0);
  const double az = g_.altitude_p * error.z() - g_.altitude_d * s.velocity_mps.z() +
                    g_.altitude_i * altitude_integral_;
  // horizontal: a PD on position, in the heading frame
  // the integral only runs once airborne, or it winds up on the ground
  const bool airborne = s.position_m.z() > kAirborneZ;
  if (airborne) {
    for (int i = 0; i < 2; ++i)
      position_integral_[i] = std::clamp(position_integral_[i] + error[i] * dt, -4.0, 4.0);
  }
  const sim::Vec3 a_world(g_.position_p * error.x() - g_.velocity_d * s.velocity_mps.x() +
                              g_.position_i * position_integral_.x(),
                          g_.position_p * error.y() - g_.velocity_d * s.velocity_mps.y() +
                              g_.position_i * position_integral_.y(),
                          0.0);
  const auto attitude = sim::eulerFromQuat(s.attitude);
  const double yaw = attitude.yaw_rad;
  const double forward = std::cos(yaw) * a_world.x() + std::sin(yaw) * a_world.y();
  const double left = -std::sin(yaw) * a_world.x() + std::cos(yaw) * a_world.y();
  // nose down (+pitch) accelerates forward, right side down (+roll) accelerates right (-left)
  // level until clear of the ground, as a pilot climbs before tilting: a tilt the ground keeps
  // the quad from winds the FC's I term up, which its I-term relax then holds while the quad
  // lifts off tilting (Betaflight SITL flips so)
  const double pitch_deg = airborne
                               ? std::clamp(std::atan2(forward, sim::kStandardGravity) * kRadToDeg,
                                            -g_.max_tilt_deg, g_.max_tilt_deg)
                               : 0.0;
  const double roll_deg = airborne
                              ? std::clamp(std::atan2(-left, sim::kStandardGravity) * kRadToDeg,
                                           -g_.max_tilt_deg, g_.max_tilt_deg)
                              : 0.0;

  // thrust ratio over hover, corrected for tilt; thrust goes with the motor command squared
  const double tilt = std::acos(std::clamp((s.attitude * sim::Vec3::UnitZ()).z(), 0.3, 1.0));
  const double ratio = std::clamp((1.0 + az / sim::kStandardGravity) / std::cos(tilt), 0.2, 2.5);
  const double command = std::clamp(hover_command_ * std::sqrt(ratio), 0.0, 1.0);
  const double throttle = std::clamp((command - fc_.motor_idle) / (1.0 - fc_.motor_idle), 0.0, 1.0);

  Sticks out;
  out.throttle_us = fc_.mincheck_us + throttle * (2000.0 - fc_.mincheck_us);
  out.roll_us = stickForTilt(0, roll_deg, attitude.roll_rad * kRadToDeg);
  out.pitch_us = stickForTilt(1, pitch_deg, attitude.pitch_rad * kRadToDeg);
  // hold heading 0: a counter-clockwise error wants a left (negative) yaw stick
  double heading_error = -yaw;
  out.yaw_us = 1500.0 + 500.0 * std::clamp(-g_.heading_p * heading_error, -1.0, 1.0);
  return out;
}

}  // namespace hil
