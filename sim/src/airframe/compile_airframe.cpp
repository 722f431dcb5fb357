#include <cmath>
#include <stdexcept>
#include <string>

#include "neatpilot/sim/airframe/airframe.hpp"

namespace sim {
namespace {

void requirePositive(double v, const char* what) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string(what) + " must be positive (got " + std::to_string(v) +
                                ")");
  }
}

void requireNonNegative(double v, const char* what) {
  if (!(v >= 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string(what) + " must not be negative (got " +
                                std::to_string(v) + ")");
  }
}

double lagAlpha(double dt, double tau) {
  return tau <= 0.0 ? 1.0 : 1.0 - std::exp(-dt / tau);
}

}  // namespace

AirframeModel compileAirframe(const AirframeSpec& s, double dt_s) {
  requirePositive(dt_s, "sim.dt_s");
  requirePositive(s.mass_kg, "airframe.mass_kg");
  requirePositive(s.inertia_kgm2.x(), "airframe.ixx_kgm2");
  requirePositive(s.inertia_kgm2.y(), "airframe.iyy_kgm2");
  requirePositive(s.inertia_kgm2.z(), "airframe.izz_kgm2");
  requirePositive(s.rotor_x_m, "airframe.rotor_x_m");
  requirePositive(s.rotor_y_m, "airframe.rotor_y_m");
  requirePositive(s.thrust_coefficient, "airframe.thrust_coefficient");
  requireNonNegative(s.torque_coefficient, "airframe.torque_coefficient");
  requirePositive(s.max_rotor_speed_radps, "airframe.max_rotor_speed_radps");
  requireNonNegative(s.motor_tau_up_s, "airframe.motor_tau_up_s");
  requireNonNegative(s.motor_tau_down_s, "airframe.motor_tau_down_s");
  requireNonNegative(s.rotor_drag_coefficient, "airframe.rotor_drag_coefficient");
  requireNonNegative(s.vibration.acc_mps2, "airframe.vibration_acc_mps2");
  requireNonNegative(s.vibration.gyro_dps, "airframe.vibration_gyro_dps");
  requireNonNegative(s.vibration.blade_pass_ratio, "airframe.vibration_blade_pass_ratio");
  for (int i = 0; i < 3; ++i) {
    requireNonNegative(s.body_drag_coefficient[i], "airframe.body_drag coefficient");
    requirePositive(s.collision_box_m[i], "airframe.collision box size");
  }
  const auto& i = s.inertia_kgm2;
  if (i.x() + i.y() < i.z() || i.y() + i.z() < i.x() || i.z() + i.x() < i.y()) {
    throw std::invalid_argument(
        "airframe inertia violates the triangle inequality (no rigid body has it)");
  }

  AirframeModel m;
  m.spec = s;
  m.dt_s = dt_s;
  m.inertia_inverse = s.inertia_kgm2.cwiseInverse();
  const double x = s.rotor_x_m, y = s.rotor_y_m, z = s.rotor_z_m;
  // Betaflight Quad X order: rear-right, front-right, rear-left, front-left
  m.rotor_position_m = {Vec3(-x, -y, z), Vec3(x, -y, z), Vec3(-x, y, z), Vec3(x, y, z)};
  // props in: 1 and 4 clockwise, 2 and 3 counter-clockwise (seen from above)
  const double flip = s.props_out ? -1.0 : 1.0;
  m.spin = {-flip, flip, flip, -flip};
  m.lag_alpha_up = lagAlpha(dt_s, s.motor_tau_up_s);
  m.lag_alpha_down = lagAlpha(dt_s, s.motor_tau_down_s);
  m.weight_n = s.mass_kg * kStandardGravity;
  m.hover_rotor_speed_radps = std::sqrt(m.weight_n / (kMotorCount * s.thrust_coefficient));
  m.hover_command = m.hover_rotor_speed_radps / s.max_rotor_speed_radps;
  m.max_thrust_n =
      kMotorCount * s.thrust_coefficient * s.max_rotor_speed_radps * s.max_rotor_speed_radps;
  m.thrust_to_weight = m.max_thrust_n / m.weight_n;
  if (m.hover_command >= 1.0) {
    throw std::invalid_argument("airframe '" + s.name + "' cannot hover: thrust to weight " +
                                std::to_string(m.thrust_to_weight) + " is below 1");
  }
  if (s.battery.enabled) {
    if (s.battery.cells < 1)
      throw std::invalid_argument("airframe.battery_cells must be at least 1");
    requirePositive(s.battery.capacity_ah, "airframe.battery_capacity_ah");
    requireNonNegative(s.battery.internal_resistance_ohm,
                       "airframe.battery_internal_resistance_ohm");
    requirePositive(s.battery.efficiency, "airframe.battery_efficiency");
  }
  m.nominal_voltage_v = s.battery.cells * s.battery.nominal_cell_v;
  return m;
}

}  // namespace sim
