// SI truth -> INAV MSP_SIMULATOR fields. The one place INAV's units and sign conventions live.
//
// INAV reads acc in milli-g and gyro in deg/s * 16, both on body axes that match FLU (x forward,
// y left, z up: level reads (0, 0, +1000), a right roll is +x, pitch-up is -y, a clockwise yaw
// is -z). Attitude is roll right-down +, pitch nose-down +, yaw clockwise from north, in tenths
// of a degree.
#pragma once

#include <array>
#include <cstdint>

#include "neatpilot/msp/messages.hpp"
#include "neatpilot/sim/frames.hpp"

namespace hil {

/// Rounds and clamps into int16 (the field saturates rather than wraps).
std::int16_t saturateI16(double v);

std::array<std::int16_t, 3> inavAccMilliG(const sim::Vec3& specific_force_body_mps2);
std::array<std::int16_t, 3> inavGyroDpsX16(const sim::Vec3& rates_body_radps);
std::array<std::int16_t, 3> inavAttitudeDecideg(const sim::Quat& q_body_to_world);
std::array<std::int16_t, 3> inavAttitudeDecideg(const sim::EulerZyx& body_to_world);

/// The magnetometer field INAV's HITL takes: a horizontal field toward world north (ENU +y),
/// on body FLU axes, scaled as the X-Plane plugin does (16000 for the unit vector; INAV stores
/// a twentieth). It turns with the quad, so INAV's heading follows the true one (east at the
/// start pose, 90 degrees).
std::array<std::int16_t, 3> inavMagBody(const sim::Quat& q_body_to_world);

/// International Standard Atmosphere pressure at an altitude above mean sea level.
std::uint32_t isaPressurePa(double altitude_m);

/// isaPressurePa for a stream of nearby altitudes, without a pow per sample: the curve is
/// linearised around the last exact point and taken again 0.5 m away from it, where the
/// linearisation is off by under 0.2 mPa (against 1 Pa steps).
class IsaPressureTracker {
 public:
  std::uint32_t pressurePa(double altitude_m);

 private:
  double anchor_m_ = 0, anchor_pa_ = -1, slope_pa_per_m_ = 0;
};

/// A GPS fix from the ENU position and velocity relative to home, home at 0 N 0 E: latitude
/// and longitude in 1e-7 degrees (about 1.1 cm), altitude in cm, NED velocity in cm/s.
void inavGpsFields(const sim::Vec3& position_enu_m, const sim::Vec3& velocity_enu_mps,
                   msp::SimulatorRequest& req);
/// The inverse: ENU position and velocity relative to home from the frame's GPS fields.
sim::Vec3 enuFromInavGps(const msp::SimulatorRequest& req);
sim::Vec3 enuVelocityFromInavGps(const msp::SimulatorRequest& req);

}  // namespace hil
