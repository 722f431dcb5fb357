#include "neatpilot/host/config/sim_config.hpp"

#include "neatpilot/host/episode/episode.hpp"

#include <stdexcept>

#include "neatpilot/host/config/settings_binding.hpp"

namespace host {
namespace {

constexpr FieldBinding<sim::AirframeSpec> kAirframeFields[] = {
    {"airframe.mass_kg", &sim::AirframeSpec::mass_kg},
    {"airframe.rotor_x_m", &sim::AirframeSpec::rotor_x_m},
    {"airframe.rotor_y_m", &sim::AirframeSpec::rotor_y_m},
    {"airframe.rotor_z_m", &sim::AirframeSpec::rotor_z_m},
    {"airframe.props_out", &sim::AirframeSpec::props_out},
    {"airframe.thrust_coefficient", &sim::AirframeSpec::thrust_coefficient},
    {"airframe.torque_coefficient", &sim::AirframeSpec::torque_coefficient},
    {"airframe.max_rotor_speed_radps", &sim::AirframeSpec::max_rotor_speed_radps},
    {"airframe.motor_tau_up_s", &sim::AirframeSpec::motor_tau_up_s},
    {"airframe.motor_tau_down_s", &sim::AirframeSpec::motor_tau_down_s},
    {"airframe.rotor_drag_coefficient", &sim::AirframeSpec::rotor_drag_coefficient},
};
constexpr FieldBinding<sim::BatterySpec> kBatteryFields[] = {
    {"airframe.battery_enabled", &sim::BatterySpec::enabled},
    {"airframe.battery_cells", &sim::BatterySpec::cells},
    {"airframe.battery_capacity_ah", &sim::BatterySpec::capacity_ah},
    {"airframe.battery_internal_resistance_ohm", &sim::BatterySpec::internal_resistance_ohm},
    {"airframe.battery_efficiency", &sim::BatterySpec::efficiency},
};
constexpr FieldBinding<sim::ImuSpec> kImuFields[] = {
    {"imu.rate_hz", &sim::ImuSpec::rate_hz},
    {"imu.gyro_noise_density", &sim::ImuSpec::gyro_noise_density},
    {"imu.gyro_random_walk", &sim::ImuSpec::gyro_random_walk},
    {"imu.gyro_bias_sigma", &sim::ImuSpec::gyro_bias_sigma},
    {"imu.acc_noise_density", &sim::ImuSpec::acc_noise_density},
    {"imu.acc_random_walk", &sim::ImuSpec::acc_random_walk},
    {"imu.acc_bias_sigma", &sim::ImuSpec::acc_bias_sigma},
    {"imu.gyro_lsb_radps", &sim::ImuSpec::gyro_lsb_radps},
    {"imu.acc_lsb_mps2", &sim::ImuSpec::acc_lsb_mps2},
    {"imu.gyro_range_radps", &sim::ImuSpec::gyro_range_radps},
    {"imu.acc_range_mps2", &sim::ImuSpec::acc_range_mps2},
};
constexpr FieldBinding<sim::WindSpec> kWindFields[] = {
    {"wind.gust_sigma_mps", &sim::WindSpec::gust_sigma_mps},
    {"wind.gust_tau_s", &sim::WindSpec::gust_tau_s},
};
constexpr FieldBinding<sim::EnvironmentSpec> kEnvironmentFields[] = {
    {"sim.ground_friction", &sim::EnvironmentSpec::ground_friction},
};
constexpr FieldBinding<sim::RandomizationSpec> kRandomizationFields[] = {
    {"randomize.enabled", &sim::RandomizationSpec::enabled},
    {"randomize.mass_fraction", &sim::RandomizationSpec::mass_fraction},
    {"randomize.inertia_fraction", &sim::RandomizationSpec::inertia_fraction},
    {"randomize.thrust_fraction", &sim::RandomizationSpec::thrust_fraction},
    {"randomize.torque_fraction", &sim::RandomizationSpec::torque_fraction},
    {"randomize.motor_tau_fraction", &sim::RandomizationSpec::motor_tau_fraction},
    {"randomize.imu_bias_scale", &sim::RandomizationSpec::imu_bias_scale},
    {"randomize.wind_speed_mps", &sim::RandomizationSpec::wind_speed_mps},
};
constexpr FieldBinding<hil::VirtualFcConfig> kFcFields[] = {
    {"fc.loop_hz", &hil::VirtualFcConfig::loop_hz},
    {"fc.angle_limit_deg", &hil::VirtualFcConfig::angle_limit_deg},
    {"fc.level_p", &hil::VirtualFcConfig::level_p},
    {"fc.dterm_lpf_hz", &hil::VirtualFcConfig::dterm_lpf_hz},
    {"fc.attitude_hz", &hil::VirtualFcConfig::attitude_hz},
    {"fc.level_lpf_hz", &hil::VirtualFcConfig::level_lpf_hz},
    {"fc.rc_smoothing_hz", &hil::VirtualFcConfig::rc_smoothing_hz},
    {"fc.motor_idle", &hil::VirtualFcConfig::motor_idle},
    {"fc.airmode", &hil::VirtualFcConfig::airmode},
};
constexpr FieldBinding<hil::SessionSpec> kSessionFields[] = {
    {"scenario.duration_s", &hil::SessionSpec::duration_s},
    {"scenario.pilot_hz", &hil::SessionSpec::pilot_hz},
    {"scenario.telemetry_hz", &hil::SessionSpec::telemetry_hz},
    {"scenario.arm_at_s", &hil::SessionSpec::arm_at_s},
    {"scenario.deflection_limit_deg", &hil::SessionSpec::deflection_limit_deg},
    {"scenario.alignment_limit_deg", &hil::SessionSpec::alignment_limit_deg},
};

}  // namespace

sim::AirframeSpec airframeSpecFrom(const Config& c) {
  sim::AirframeSpec s;
  bindFields<sim::AirframeSpec>(c, kAirframeFields, s);
  bindFields<sim::BatterySpec>(c, kBatteryFields, s.battery);
  s.name = c.getString("airframe.name");
  s.inertia_kgm2 = {c.getDouble("airframe.ixx_kgm2"), c.getDouble("airframe.iyy_kgm2"),
                    c.getDouble("airframe.izz_kgm2")};
  s.body_drag_coefficient = {c.getDouble("airframe.body_drag_x"),
                             c.getDouble("airframe.body_drag_y"),
                             c.getDouble("airframe.body_drag_z")};
  s.collision_box_m = {c.getDouble("airframe.collision_x_m"), c.getDouble("airframe.collision_y_m"),
                       c.getDouble("airframe.collision_z_m")};
  return s;
}

sim::EnvironmentSpec environmentFrom(const Config& c) {
  sim::EnvironmentSpec e;
  bindFields<sim::ImuSpec>(c, kImuFields, e.imu);
  bindFields<sim::WindSpec>(c, kWindFields, e.wind);
  bindFields<sim::EnvironmentSpec>(c, kEnvironmentFields, e);
  e.wind.mean_mps = {c.getDouble("wind.mean_x_mps"), c.getDouble("wind.mean_y_mps"),
                     c.getDouble("wind.mean_z_mps")};
  e.bounds.min_m = {c.getDouble("bounds.min_x_m"), c.getDouble("bounds.min_y_m"),
                    c.getDouble("bounds.min_z_m")};
  e.bounds.max_m = {c.getDouble("bounds.max_x_m"), c.getDouble("bounds.max_y_m"),
                    c.getDouble("bounds.max_z_m")};
  if ((e.bounds.min_m.array() >= e.bounds.max_m.array()).any()) {
    throw ConfigError("[bounds]: every min_*_m must be below its max_*_m");
  }
  return e;
}

sim::RandomizationSpec randomizationFrom(const Config& c) {
  sim::RandomizationSpec r;
  bindFields<sim::RandomizationSpec>(c, kRandomizationFields, r);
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
  bindFields<hil::VirtualFcConfig>(c, kFcFields, f);
  const auto& mode = c.getString("fc.mode");
  if (mode == "angle") {
    f.mode = hil::FlightMode::Angle;
  } else if (mode == "acro") {
    f.mode = hil::FlightMode::Acro;
  } else {
    throw ConfigError("fc.mode: '" + mode + "' is neither angle nor acro");
  }
  // each key written out, so that a test finds every key this reads
  f.pid[0] = {c.getDouble("fc.roll_p"), c.getDouble("fc.roll_i"), c.getDouble("fc.roll_d"),
              c.getDouble("fc.roll_f")};
  f.pid[1] = {c.getDouble("fc.pitch_p"), c.getDouble("fc.pitch_i"), c.getDouble("fc.pitch_d"),
              c.getDouble("fc.pitch_f")};
  f.pid[2] = {c.getDouble("fc.yaw_p"), c.getDouble("fc.yaw_i"), c.getDouble("fc.yaw_d"),
              c.getDouble("fc.yaw_f")};
  for (auto& r : f.rates) r = {c.getDouble("fc.rc_rate"), c.getDouble("fc.super_rate"), 0.0};
  try {
    (void)hil::compileFcConfig(f);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("[fc]: ") + e.what());
  }
  return f;
}

hil::SessionSpec sessionSpecFrom(const Config& c) {
  hil::SessionSpec s;
  bindFields<hil::SessionSpec>(c, kSessionFields, s);
  // an airborne start is held at its pose until the FC has armed
  s.hold_until_armed = c.getDouble("scenario.start_z_m") > 0;
  return s;
}

sim::InitialPose startPoseFrom(const Config& c, const sim::AirframeModel& model) {
  return startPose(model, c.getDouble("scenario.start_z_m"));
}

}  // namespace host

namespace host {

void appendSimBoundDefaults(std::vector<BoundDefault>& out) {
  appendBoundDefaults<sim::AirframeSpec>(kAirframeFields, out);
  appendBoundDefaults<sim::BatterySpec>(kBatteryFields, out);
  appendBoundDefaults<sim::ImuSpec>(kImuFields, out);
  appendBoundDefaults<sim::WindSpec>(kWindFields, out);
  appendBoundDefaults<sim::EnvironmentSpec>(kEnvironmentFields, out);
  appendBoundDefaults<sim::RandomizationSpec>(kRandomizationFields, out);
  appendBoundDefaults<hil::VirtualFcConfig>(kFcFields, out);
  appendBoundDefaults<hil::SessionSpec>(kSessionFields, out);
}

}  // namespace host
