#include "neatpilot/host/sim_config.hpp"

#include "neatpilot/host/episode.hpp"

#include <stdexcept>

namespace host {

sim::AirframeSpec airframeSpecFrom(const Config& c) {
  sim::AirframeSpec s;
  s.name = c.getString("airframe.name");
  s.mass_kg = c.getDouble("airframe.mass_kg");
  s.inertia_kgm2 = {c.getDouble("airframe.ixx_kgm2"), c.getDouble("airframe.iyy_kgm2"),
                    c.getDouble("airframe.izz_kgm2")};
  s.rotor_x_m = c.getDouble("airframe.rotor_x_m");
  s.rotor_y_m = c.getDouble("airframe.rotor_y_m");
  s.rotor_z_m = c.getDouble("airframe.rotor_z_m");
  s.props_out = c.getBool("airframe.props_out");
  s.thrust_coefficient = c.getDouble("airframe.thrust_coefficient");
  s.torque_coefficient = c.getDouble("airframe.torque_coefficient");
  s.max_rotor_speed_radps = c.getDouble("airframe.max_rotor_speed_radps");
  s.motor_tau_up_s = c.getDouble("airframe.motor_tau_up_s");
  s.motor_tau_down_s = c.getDouble("airframe.motor_tau_down_s");
  s.rotor_drag_coefficient = c.getDouble("airframe.rotor_drag_coefficient");
  s.body_drag_coefficient = {c.getDouble("airframe.body_drag_x"),
                             c.getDouble("airframe.body_drag_y"),
                             c.getDouble("airframe.body_drag_z")};
  s.collision_box_m = {c.getDouble("airframe.collision_x_m"), c.getDouble("airframe.collision_y_m"),
                       c.getDouble("airframe.collision_z_m")};
  s.battery.enabled = c.getBool("airframe.battery_enabled");
  s.battery.cells = c.getInt("airframe.battery_cells");
  s.battery.capacity_ah = c.getDouble("airframe.battery_capacity_ah");
  s.battery.internal_resistance_ohm = c.getDouble("airframe.battery_internal_resistance_ohm");
  s.battery.efficiency = c.getDouble("airframe.battery_efficiency");
  return s;
}

sim::EnvironmentSpec environmentFrom(const Config& c) {
  sim::EnvironmentSpec e;
  e.imu.rate_hz = c.getDouble("imu.rate_hz");
  e.imu.gyro_noise_density = c.getDouble("imu.gyro_noise_density");
  e.imu.gyro_random_walk = c.getDouble("imu.gyro_random_walk");
  e.imu.gyro_bias_sigma = c.getDouble("imu.gyro_bias_sigma");
  e.imu.acc_noise_density = c.getDouble("imu.acc_noise_density");
  e.imu.acc_random_walk = c.getDouble("imu.acc_random_walk");
  e.imu.acc_bias_sigma = c.getDouble("imu.acc_bias_sigma");
  e.imu.gyro_lsb_radps = c.getDouble("imu.gyro_lsb_radps");
  e.imu.acc_lsb_mps2 = c.getDouble("imu.acc_lsb_mps2");
  e.imu.gyro_range_radps = c.getDouble("imu.gyro_range_radps");
  e.imu.acc_range_mps2 = c.getDouble("imu.acc_range_mps2");
  e.wind.mean_mps = {c.getDouble("wind.mean_x_mps"), c.getDouble("wind.mean_y_mps"),
                     c.getDouble("wind.mean_z_mps")};
  e.wind.gust_sigma_mps = c.getDouble("wind.gust_sigma_mps");
  e.wind.gust_tau_s = c.getDouble("wind.gust_tau_s");
  e.bounds.min_m = {c.getDouble("bounds.min_x_m"), c.getDouble("bounds.min_y_m"),
                    c.getDouble("bounds.min_z_m")};
  e.bounds.max_m = {c.getDouble("bounds.max_x_m"), c.getDouble("bounds.max_y_m"),
                    c.getDouble("bounds.max_z_m")};
  if ((e.bounds.min_m.array() >= e.bounds.max_m.array()).any()) {
    throw ConfigError("[bounds]: every min_*_m must be below its max_*_m");
  }
  e.ground_friction = c.getDouble("sim.ground_friction");
  return e;
}

sim::RandomizationSpec randomizationFrom(const Config& c) {
  sim::RandomizationSpec r;
  r.enabled = c.getBool("randomize.enabled");
  r.mass_fraction = c.getDouble("randomize.mass_fraction");
  r.inertia_fraction = c.getDouble("randomize.inertia_fraction");
  r.thrust_fraction = c.getDouble("randomize.thrust_fraction");
  r.torque_fraction = c.getDouble("randomize.torque_fraction");
  r.motor_tau_fraction = c.getDouble("randomize.motor_tau_fraction");
  r.imu_bias_scale = c.getDouble("randomize.imu_bias_scale");
  r.wind_speed_mps = c.getDouble("randomize.wind_speed_mps");
  return r;
}

sim::AirframeModel airframeModelFrom(const Config& c) {
  try {
    return sim::compileAirframe(airframeSpecFrom(c), c.getDouble("sim.dt_s"));
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("airframe '") + c.getString("airframe.name") + "': " + e.what());
  }
}

}  // namespace host

namespace host {

hil::VirtualFcConfig fcConfigFrom(const Config& c) {
  hil::VirtualFcConfig f;
  f.loop_hz = c.getDouble("fc.loop_hz");
  const auto& mode = c.getString("fc.mode");
  if (mode == "angle") {
    f.mode = hil::FlightMode::Angle;
  } else if (mode == "acro") {
    f.mode = hil::FlightMode::Acro;
  } else {
    throw ConfigError("fc.mode: '" + mode + "' is neither angle nor acro");
  }
  const char* axes[3] = {"roll", "pitch", "yaw"};
  for (std::size_t a = 0; a < 3; ++a) {
    const std::string k = std::string("fc.") + axes[a];
    f.pid[a] = {c.getDouble(k + "_p"), c.getDouble(k + "_i"), c.getDouble(k + "_d"),
                c.getDouble(k + "_f")};
    f.rates[a] = {c.getDouble("fc.rc_rate"), c.getDouble("fc.super_rate"), 0.0};
  }
  f.angle_limit_deg = c.getDouble("fc.angle_limit_deg");
  f.level_p = c.getDouble("fc.level_p");
  f.dterm_lpf_hz = c.getDouble("fc.dterm_lpf_hz");
  f.attitude_hz = c.getDouble("fc.attitude_hz");
  f.level_lpf_hz = c.getDouble("fc.level_lpf_hz");
  f.rc_smoothing_hz = c.getDouble("fc.rc_smoothing_hz");
  f.motor_idle = c.getDouble("fc.motor_idle");
  f.airmode = c.getBool("fc.airmode");
  try {
    (void)hil::compileFcConfig(f);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("[fc]: ") + e.what());
  }
  return f;
}

hil::SessionSpec sessionSpecFrom(const Config& c) {
  hil::SessionSpec s;
  s.duration_s = c.getDouble("scenario.duration_s");
  s.pilot_hz = c.getDouble("scenario.pilot_hz");
  s.telemetry_hz = c.getDouble("scenario.telemetry_hz");
  s.arm_at_s = c.getDouble("scenario.arm_at_s");
  s.deflection_limit_deg = c.getDouble("scenario.deflection_limit_deg");
  s.alignment_limit_deg = c.getDouble("scenario.alignment_limit_deg");
  // an airborne start is held at its pose until the FC has armed
  s.hold_until_armed = c.getDouble("scenario.start_z_m") > 0;
  return s;
}

sim::InitialPose startPoseFrom(const Config& c, const sim::AirframeModel& model) {
  return startPose(model, c.getDouble("scenario.start_z_m"));
}

}  // namespace host
