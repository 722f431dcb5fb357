#include "neatpilot/sim/airframe/rotors.hpp"

#include <algorithm>
#include <cmath>

namespace sim {

double commandedRotorSpeed(const AirframeModel& m, double command, double voltage_scale) {
  return std::clamp(command, 0.0, 1.0) * m.spec.max_rotor_speed_radps * voltage_scale;
}

void advanceRotors(const AirframeModel& m, const MotorCommand& command, double voltage_scale,
                   std::array<double, kMotorCount>& speed) {
  for (int i = 0; i < kMotorCount; ++i) {
    const double target = commandedRotorSpeed(m, command[i], voltage_scale);
    const double alpha = target > speed[i] ? m.lag_alpha_up : m.lag_alpha_down;
    speed[i] += alpha * (target - speed[i]);
  }
}

BodyWrench rotorWrench(const AirframeModel& m, const std::array<double, kMotorCount>& speed,
                       const Vec3& air_velocity_body) {
  BodyWrench w{Vec3::Zero(), Vec3::Zero(), 0.0};
  const Vec3 v_in_plane(air_velocity_body.x(), air_velocity_body.y(), 0.0);
  for (int i = 0; i < kMotorCount; ++i) {
    const double omega = speed[i];
    const double omega_sq = omega * omega;
    const double thrust = m.spec.thrust_coefficient * omega_sq;
    // rotor drag opposes the in-plane airflow, in proportion to rotor speed
    const Vec3 f =
        Vec3(0.0, 0.0, thrust) - (m.spec.rotor_drag_coefficient * std::abs(omega)) * v_in_plane;
    w.force_n += f;
    w.torque_nm += m.rotor_position_m[i].cross(f);
    // a rotor spinning counter-clockwise drives the body clockwise (-z), and vice versa
    w.torque_nm.z() -= m.spin[i] * m.spec.torque_coefficient * omega_sq;
    w.power_w += m.spec.torque_coefficient * omega_sq * std::abs(omega);
  }
  return w;
}

Vec3 bodyDrag(const AirframeModel& m, const Vec3& v) {
  return -(m.spec.body_drag_coefficient.array() * v.array() * v.array().abs()).matrix();
}

}  // namespace sim
