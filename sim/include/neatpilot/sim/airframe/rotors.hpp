// Rotor stage: lagged rotor speeds, then thrust, yaw reaction torque and rotor drag as one body
// wrench. Pure: reads the model, writes only the speeds it is given.
#pragma once

#include "neatpilot/sim/airframe/airframe.hpp"

namespace sim {

struct BodyWrench {
  Vec3 force_n;        // body frame
  Vec3 torque_nm;      // body frame, about the centre of mass
  double power_w = 0;  // shaft power of all rotors
};

/// Commanded steady-state speed for a command (clamped to 0..1) at a battery voltage scale.
double commandedRotorSpeed(const AirframeModel& m, double command, double voltage_scale);

/// Moves each rotor speed one dt toward its commanded speed (asymmetric first-order lag).
void advanceRotors(const AirframeModel& m, const MotorCommand& command, double voltage_scale,
                   std::array<double, kMotorCount>& rotor_speed_radps);

/// The wrench of the rotors at their current speeds; `air_velocity_body` is the body's velocity
/// relative to the air, which drives rotor drag.
BodyWrench rotorWrench(const AirframeModel& m,
                       const std::array<double, kMotorCount>& rotor_speed_radps,
                       const Vec3& air_velocity_body);

/// Quadratic body drag against the air-relative velocity, body frame.
Vec3 bodyDrag(const AirframeModel& m, const Vec3& air_velocity_body);

}  // namespace sim
