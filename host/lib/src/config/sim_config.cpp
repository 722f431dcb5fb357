#include "neatpilot/host/config/sim_config.hpp"

#include "neatpilot/host/episode/episode.hpp"

#include <stdexcept>

#include "neatpilot/host/config/settings_binding.hpp"

namespace host {
namespace {

constexpr FieldSetting<sim::AirframeSpec> kAirframeFields[] = {
    {"airframe.mass_kg", &sim::AirframeSpec::mass_kg, 0.005, 50, "kg", "take-off mass"},
    {"airframe.rotor_x_m", &sim::AirframeSpec::rotor_x_m, 0.001, 2, "m",
     "rotor hub offset along body x (Quad X)"},
    {"airframe.rotor_y_m", &sim::AirframeSpec::rotor_y_m, 0.001, 2, "m",
     "rotor hub offset along body y"},
    {"airframe.rotor_z_m", &sim::AirframeSpec::rotor_z_m, -1, 1, "m",
     "rotor plane height above the centre of mass"},
    {"airframe.props_out", &sim::AirframeSpec::props_out,
     "reversed spin (Betaflight yaw_motors_reversed); false = props in"},
    {"airframe.thrust_coefficient", &sim::AirframeSpec::thrust_coefficient, 1e-12, 1, "N/(rad/s)^2",
     "rotor thrust = coefficient * speed^2"},
    {"airframe.torque_coefficient", &sim::AirframeSpec::torque_coefficient, 0, 1, "N m/(rad/s)^2",
     "rotor yaw reaction torque = coefficient * speed^2"},
    {"airframe.max_rotor_speed_radps", &sim::AirframeSpec::max_rotor_speed_radps, 1, 100000,
     "rad/s", "rotor speed at full command and nominal voltage"},
    {"airframe.motor_tau_up_s", &sim::AirframeSpec::motor_tau_up_s, 0, 1, "s",
     "rotor lag time constant, speeding up"},
    {"airframe.motor_tau_down_s", &sim::AirframeSpec::motor_tau_down_s, 0, 1, "s",
     "rotor lag time constant, slowing down"},
    {"airframe.rotor_drag_coefficient", &sim::AirframeSpec::rotor_drag_coefficient, 0, 1,
     "N/(m/s)/(rad/s)", "in-plane drag of each rotor, per unit rotor speed"},
    {"airframe.ixx_kgm2", &sim::AirframeSpec::inertia_kgm2, 0, 1e-8, 10, "kg m^2",
     "moment of inertia about body x"},
    {"airframe.iyy_kgm2", &sim::AirframeSpec::inertia_kgm2, 1, 1e-8, 10, "kg m^2",
     "moment of inertia about body y"},
    {"airframe.izz_kgm2", &sim::AirframeSpec::inertia_kgm2, 2, 1e-8, 10, "kg m^2",
     "moment of inertia about body z"},
    {"airframe.body_drag_x", &sim::AirframeSpec::body_drag_coefficient, 0, 0, 100, "N/(m/s)^2",
     "quadratic body drag along body x"},
    {"airframe.body_drag_y", &sim::AirframeSpec::body_drag_coefficient, 1, 0, 100, "N/(m/s)^2",
     "quadratic body drag along body y"},
    {"airframe.body_drag_z", &sim::AirframeSpec::body_drag_coefficient, 2, 0, 100, "N/(m/s)^2",
     "quadratic body drag along body z"},
    {"airframe.collision_x_m", &sim::AirframeSpec::collision_box_m, 0, 0.001, 5, "m",
     "collision box length"},
    {"airframe.collision_y_m", &sim::AirframeSpec::collision_box_m, 1, 0.001, 5, "m",
     "collision box width"},
    {"airframe.collision_z_m", &sim::AirframeSpec::collision_box_m, 2, 0.001, 5, "m",
     "collision box height"},
};
constexpr FieldSetting<sim::BatterySpec> kBatteryFields[] = {
    {"airframe.battery_enabled", &sim::BatterySpec::enabled,
     "model voltage sag under load (off: the rotors always see the nominal voltage)"},
    {"airframe.battery_cells", &sim::BatterySpec::cells, 1, 14, "cells",
     "lithium-polymer cells in series"},
    {"airframe.battery_capacity_ah", &sim::BatterySpec::capacity_ah, 0.01, 100, "Ah",
     "pack capacity"},
    {"airframe.battery_internal_resistance_ohm", &sim::BatterySpec::internal_resistance_ohm, 0, 10,
     "ohm", "whole pack"},
    {"airframe.battery_efficiency", &sim::BatterySpec::efficiency, 0.05, 1, "",
     "shaft power over electrical power"},
};
constexpr FieldSetting<sim::VibrationSpec> kVibrationFields[] = {
    {"airframe.vibration_acc_mps2", &sim::VibrationSpec::acc_mps2, 0, 100, "m/s^2",
     "rotor vibration on the accelerometer: one rotor's amplitude at full speed, once per turn in "
     "the rotor plane, growing with speed squared (0 = off until a measured spectrum backs one)"},
    {"airframe.vibration_gyro_dps", &sim::VibrationSpec::gyro_dps, 0, 1000, "deg/s",
     "rotor vibration on the gyro: one rotor's amplitude at full speed, once per turn, growing "
     "with speed squared (0 = off)"},
    {"airframe.vibration_blade_pass_ratio", &sim::VibrationSpec::blade_pass_ratio, 0, 10, "",
     "the twice-per-turn harmonic (a two-blade prop's thrust ripple) over the once-per-turn one"},
};
constexpr FieldSetting<sim::ImuSpec> kImuFields[] = {
    {"imu.rate_hz", &sim::ImuSpec::rate_hz, 1, 100000, "Hz",
     "IMU sample rate; must divide 1 / sim.dt_s"},
    FieldSetting<sim::ImuSpec>{"imu.gyro_noise_density", &sim::ImuSpec::gyro_noise_density, 0, 1,
                               "rad/s/sqrt(Hz)", "gyro white noise"}
        .withDefault("0.0003394"),
    FieldSetting<sim::ImuSpec>{"imu.gyro_random_walk", &sim::ImuSpec::gyro_random_walk, 0, 1,
                               "rad/s^2/sqrt(Hz)", "gyro bias random walk"}
        .withDefault("3.8785e-5"),
    FieldSetting<sim::ImuSpec>{"imu.gyro_bias_sigma", &sim::ImuSpec::gyro_bias_sigma, 0, 1, "rad/s",
                               "gyro turn-on bias (1 sigma)"}
        .withDefault("0.0087"),
    FieldSetting<sim::ImuSpec>{"imu.acc_noise_density", &sim::ImuSpec::acc_noise_density, 0, 1,
                               "m/s^2/sqrt(Hz)", "accelerometer white noise"}
        .withDefault("0.004"),
    FieldSetting<sim::ImuSpec>{"imu.acc_random_walk", &sim::ImuSpec::acc_random_walk, 0, 1,
                               "m/s^3/sqrt(Hz)", "accelerometer bias random walk"}
        .withDefault("0.006"),
    FieldSetting<sim::ImuSpec>{"imu.acc_bias_sigma", &sim::ImuSpec::acc_bias_sigma, 0, 10, "m/s^2",
                               "accelerometer turn-on bias (1 sigma)"}
        .withDefault("0.196"),
    {"imu.gyro_lsb_radps", &sim::ImuSpec::gyro_lsb_radps, 0, 1, "rad/s",
     "gyro quantisation step (0 = none)"},
    {"imu.acc_lsb_mps2", &sim::ImuSpec::acc_lsb_mps2, 0, 1, "m/s^2",
     "accelerometer quantisation step (0 = none)"},
    {"imu.gyro_range_radps", &sim::ImuSpec::gyro_range_radps, 0.1, 200, "rad/s",
     "gyro full scale (2000 deg/s)"},
    {"imu.acc_range_mps2", &sim::ImuSpec::acc_range_mps2, 1, 2000, "m/s^2",
     "accelerometer full scale (16 g)"},
};
constexpr FieldSetting<sim::WindSpec> kWindFields[] = {
    {"wind.gust_sigma_mps", &sim::WindSpec::gust_sigma_mps, 0, 30, "m/s",
     "gust standard deviation per axis"},
    {"wind.gust_tau_s", &sim::WindSpec::gust_tau_s, 0.01, 100, "s",
     "gust correlation time (Dryden L / V)"},
    {"wind.mean_x_mps", &sim::WindSpec::mean_mps, 0, -50, 50, "m/s", "mean wind toward world east"},
    {"wind.mean_y_mps", &sim::WindSpec::mean_mps, 1, -50, 50, "m/s",
     "mean wind toward world north"},
    {"wind.mean_z_mps", &sim::WindSpec::mean_mps, 2, -50, 50, "m/s", "mean wind upward"},
};
constexpr FieldSetting<sim::BoundsSpec> kBoundsFields[] = {
    {"bounds.min_x_m", &sim::BoundsSpec::min_m, 0, -1e4, 1e4, "m", "bounding box, world east"},
    {"bounds.min_y_m", &sim::BoundsSpec::min_m, 1, -1e4, 1e4, "m", "bounding box, world north"},
    {"bounds.min_z_m", &sim::BoundsSpec::min_m, 2, -1e4, 1e4, "m",
     "bounding box, world up (the ground is at 0)"},
    {"bounds.max_x_m", &sim::BoundsSpec::max_m, 0, -1e4, 1e4, "m", "bounding box, world east"},
    {"bounds.max_y_m", &sim::BoundsSpec::max_m, 1, -1e4, 1e4, "m", "bounding box, world north"},
    {"bounds.max_z_m", &sim::BoundsSpec::max_m, 2, -1e4, 1e4, "m", "bounding box, world up"},
};
constexpr FieldSetting<sim::EnvironmentSpec> kEnvironmentFields[] = {
    {"sim.ground_friction", &sim::EnvironmentSpec::ground_friction, 0, 5, "",
     "Coulomb friction of the ground contact"},
};
constexpr FieldSetting<sim::RandomizationSpec> kRandomizationFields[] = {
    {"randomize.enabled", &sim::RandomizationSpec::enabled,
     "per-episode spread of airframe, IMU and wind"},
    {"randomize.mass_fraction", &sim::RandomizationSpec::mass_fraction, 0, 0.5, "",
     "mass scaled by 1 + U(-f, f)"},
    {"randomize.inertia_fraction", &sim::RandomizationSpec::inertia_fraction, 0, 0.5, "",
     "each moment scaled by 1 + U(-f, f)"},
    {"randomize.thrust_fraction", &sim::RandomizationSpec::thrust_fraction, 0, 0.5, "",
     "thrust coefficient scaled by 1 + U(-f, f)"},
    {"randomize.torque_fraction", &sim::RandomizationSpec::torque_fraction, 0, 0.5, "",
     "torque coefficient scaled by 1 + U(-f, f)"},
    {"randomize.motor_tau_fraction", &sim::RandomizationSpec::motor_tau_fraction, 0, 0.9, "",
     "motor lag scaled by 1 + U(-f, f)"},
    {"randomize.imu_bias_scale", &sim::RandomizationSpec::imu_bias_scale, 0, 10, "",
     "bias sigmas scaled by 1 + U(0, s)"},
    {"randomize.wind_speed_mps", &sim::RandomizationSpec::wind_speed_mps, 0, 30, "m/s",
     "extra mean wind U(0, s), random heading"},
};
constexpr FieldSetting<hil::VirtualFcConfig> kFcFields[] = {
    {"fc.loop_hz", &hil::VirtualFcConfig::loop_hz, 10, 32000, "Hz",
     "virtual FC loop rate; must divide the physics rate"},
    {"fc.angle_limit_deg", &hil::VirtualFcConfig::angle_limit_deg, 5, 85, "deg",
     "angle mode: full stick tilt"},
    {"fc.level_p", &hil::VirtualFcConfig::level_p, 0, 200, "",
     "angle mode gain: level_p / 10 deg/s per degree"},
    {"fc.level_f", &hil::VirtualFcConfig::level_f, 0, 200, "",
     "angle mode's stick feedforward: level_f / 100 of the stick's angle speed joins the level "
     "rate (Betaflight 4.5 on: 50; 0 = off, as before 4.5)"},
    {"fc.angle_feedforward_smoothing_ms", &hil::VirtualFcConfig::angle_feedforward_smoothing_ms, 0,
     1000, "ms", "PT3 on angle mode's stick feedforward (Betaflight: 80)"},
    {"fc.angle_rate_feedforward", &hil::VirtualFcConfig::angle_rate_feedforward,
     "the rate PID's F acts on angle mode's rate output too (Betaflight before 4.5)"},
    {"fc.feedforward_smooth_factor", &hil::VirtualFcConfig::feedforward_smooth_factor, 0, 95, "%",
     "PT1 on the stick's speed from RC frame to frame (Betaflight: 65)"},
    {"fc.feedforward_jitter_factor", &hil::VirtualFcConfig::feedforward_jitter_factor, 0, 100,
     "RC steps", "stick steps smaller than this get less feedforward (Betaflight: 7)"},
    {"fc.feedforward_boost", &hil::VirtualFcConfig::feedforward_boost, 0, 50, "",
     "tenths of the stick's acceleration added to its feedforward (Betaflight: 15)"},
    {"fc.inav_level_p", &hil::VirtualFcConfig::inav_level_p, 0, 255, "",
     "fc.model = inav: INAV's P of LEVEL, inav_level_p / 6.56 deg/s per degree"},
    {"fc.inav_level_lpf_hz", &hil::VirtualFcConfig::inav_level_lpf_hz, 0, 255, "Hz",
     "fc.model = inav: PT1 on the level rate (INAV's I of LEVEL; 0 = off)"},
    {"fc.inav_rc_expo", &hil::VirtualFcConfig::inav_rc_expo, 0, 100, "%",
     "fc.model = inav: INAV's rc_expo, the stick's curve to its tilt"},
    {"fc.inav_max_rate_dps", &hil::VirtualFcConfig::inav_max_rate_dps, 10, 1800, "deg/s",
     "fc.model = inav: the level rate's bound (INAV: 10 times roll_rate / pitch_rate)"},
    {"fc.inav_yaw_rate_dps", &hil::VirtualFcConfig::inav_yaw_rate_dps, 0, 1800, "deg/s",
     "fc.model = inav: the yaw rate at full stick (10 times INAV's yaw_rate; INAV: 200; 0 = "
     "Betaflight's yaw curve, as the virtual FC flew before it)"},
    {"fc.inav_rc_yaw_expo", &hil::VirtualFcConfig::inav_rc_yaw_expo, 0, 100, "%",
     "fc.model = inav: INAV's rc_yaw_expo, the yaw stick's curve (INAV: 20)"},
    {"fc.inav_rate_loop", &hil::VirtualFcConfig::inav_rate_loop,
     "fc.model = inav: INAV's rate loop (its gyro filters, Kalman, PID with D-boost and control "
     "derivative); off: Betaflight's PID alone, as the virtual FC flew before it"},
    {"fc.inav_estimator", &hil::VirtualFcConfig::inav_estimator,
     "fc.model = inav: INAV's attitude estimate (accelerometer weighed by its nearness to 1 g and "
     "the rotation rate, the gyro's drift learnt); off: Betaflight's, as the virtual FC flew "
     "before it"},
    {"fc.inav_ahrs_dcm_kp", &hil::VirtualFcConfig::inav_ahrs_dcm_kp, 0, 65535, "",
     "fc.model = inav: the estimate's pull toward the accelerometer (ahrs_dcm_kp, INAV units: "
     "2000 = 0.2)"},
    {"fc.inav_ahrs_dcm_ki", &hil::VirtualFcConfig::inav_ahrs_dcm_ki, 0, 65535, "",
     "fc.model = inav: how fast the estimate learns the gyro's drift (ahrs_dcm_ki, INAV "
     "units: 50 = 0.005)"},
    {"fc.inav_ahrs_acc_ignore_rate_dps", &hil::VirtualFcConfig::inav_ahrs_acc_ignore_rate_dps, 0,
     30, "deg/s",
     "fc.model = inav: armed, the accelerometer is muted around this rotation rate "
     "(ahrs_acc_ignore_rate; 0 = never; INAV: 15)"},
    {"fc.inav_ahrs_acc_ignore_slope_dps", &hil::VirtualFcConfig::inav_ahrs_acc_ignore_slope_dps, 0,
     10, "deg/s",
     "fc.model = inav: the muting fades in over the rate plus and minus this "
     "(ahrs_acc_ignore_slope; "
     "INAV: 5)"},
    {"fc.inav_looptime_us", &hil::VirtualFcConfig::inav_looptime_us, 125, 10000, "us",
     "fc.model = inav: INAV's PID loop period (looptime; INAV: 500)"},
    {"fc.inav_hitl_period_ms", &hil::VirtualFcConfig::inav_hitl_period_ms, 0, 100, "ms",
     "fc.model = inav: how often INAV gets a gyro sample in HITL (sitl.inav_period_ms: 2, a USB "
     "board: hitl.period_ms, 10); INAV filters its gyro in place each loop, so a sample passes "
     "its main PT1 once, at the loop's coefficient, and skips the anti-aliasing PT1 (0: INAV's "
     "own gyro, every loop)"},
    {"fc.inav_gyro_anti_alias_hz", &hil::VirtualFcConfig::inav_gyro_anti_alias_hz, 0, 4000, "Hz",
     "fc.model = inav: the gyro's first PT1 (gyro_anti_aliasing_lpf_hz; 0 = off; INAV: 250)"},
    {"fc.inav_gyro_lpf_hz", &hil::VirtualFcConfig::inav_gyro_lpf_hz, 0, 4000, "Hz",
     "fc.model = inav: the gyro's main PT1 (gyro_main_lpf_hz; 0 = off; INAV: 60)"},
    {"fc.inav_kalman_q", &hil::VirtualFcConfig::inav_kalman_q, 0, 1000, "",
     "fc.model = inav: the gyro Kalman's process noise (setpoint_kalman_q; 0 = off; INAV: 100)"},
    {"fc.inav_dterm_lpf_hz", &hil::VirtualFcConfig::inav_dterm_lpf_hz, 0, 1000, "Hz",
     "fc.model = inav: PT2 on the D term (dterm_lpf_hz; 0 = off; INAV: 110)"},
    {"fc.inav_d_boost_min", &hil::VirtualFcConfig::inav_d_boost_min, 0, 1, "",
     "fc.model = inav: D's scale while the sticks move fast (d_boost_min; INAV: 0.5)"},
    {"fc.inav_d_boost_max", &hil::VirtualFcConfig::inav_d_boost_max, 1, 3, "",
     "fc.model = inav: D's scale while the gyro moves fast (d_boost_max; INAV: 1.25)"},
    {"fc.dterm_lpf_hz", &hil::VirtualFcConfig::dterm_lpf_hz, 0, 1000, "Hz",
     "D-term low-pass 1 (PT1) cutoff, its minimum when dynamic (0 = off; Betaflight: 75)"},
    {"fc.dterm_lpf_dyn_max_hz", &hil::VirtualFcConfig::dterm_lpf_dyn_max_hz, 0, 1000, "Hz",
     "D-term low-pass 1 at full throttle (at most dterm_lpf_hz: static; Betaflight: 150)"},
    {"fc.dterm_lpf2_hz", &hil::VirtualFcConfig::dterm_lpf2_hz, 0, 1000, "Hz",
     "D-term low-pass 2 (PT1) cutoff (0 = off; Betaflight: 150)"},
    {"fc.gyro_lpf_hz", &hil::VirtualFcConfig::gyro_lpf_hz, 0, 4000, "Hz",
     "gyro low-pass 1 (PT1) cutoff, its minimum when dynamic (0 = off; Betaflight: 250)"},
    {"fc.gyro_lpf_dyn_max_hz", &hil::VirtualFcConfig::gyro_lpf_dyn_max_hz, 0, 4000, "Hz",
     "gyro low-pass 1 at full throttle (at most gyro_lpf_hz: static; Betaflight: 500)"},
    {"fc.gyro_lpf2_hz", &hil::VirtualFcConfig::gyro_lpf2_hz, 0, 4000, "Hz",
     "gyro low-pass 2 (PT1) cutoff (0 = off; Betaflight: 500)"},
    {"fc.dyn_lpf_expo", &hil::VirtualFcConfig::dyn_lpf_expo, 0, 10, "",
     "how fast the dynamic low-passes rise with the throttle (Betaflight: 5)"},
    {"fc.d_max_gain", &hil::VirtualFcConfig::d_max_gain, 0, 100, "",
     "D-max: the gyro's acceleration's share of the boost (Betaflight 2025.12: 37, master: 0)"},
    {"fc.d_max_advance", &hil::VirtualFcConfig::d_max_advance, 0, 200, "",
     "D-max: the setpoint's speed's share, acro axes (Betaflight 2025.12: 20, master: 35)"},
    {"fc.tpa_rate", &hil::VirtualFcConfig::tpa_rate, 0, 100, "%",
     "TPA: D taken off from the breakpoint to full throttle (0 = off; Betaflight: 65)"},
    {"fc.tpa_breakpoint_us", &hil::VirtualFcConfig::tpa_breakpoint_us, 1000, 2000, "us",
     "TPA's breakpoint (Betaflight: 1350)"},
    {"fc.tpa_low_rate", &hil::VirtualFcConfig::tpa_low_rate, 0, 100, "%",
     "D taken off at zero throttle until the throttle first passes tpa_low_breakpoint_us "
     "(Betaflight: 20)"},
    {"fc.tpa_low_breakpoint_us", &hil::VirtualFcConfig::tpa_low_breakpoint_us, 1000, 2000, "us",
     "the low TPA's breakpoint (Betaflight: 1050)"},
    {"fc.iterm_relax_cutoff_hz", &hil::VirtualFcConfig::iterm_relax_cutoff_hz, 0, 100, "Hz",
     "I-term relax on roll and pitch: the I term rests while the setpoint's high-pass at this "
     "cutoff nears 40 deg/s, 8 in angle mode (0 = off; Betaflight: 15)"},
    {"fc.anti_gravity_gain", &hil::VirtualFcConfig::anti_gravity_gain, 0, 250, "",
     "anti-gravity: I (and P) boosted on fast throttle changes (0 = off; Betaflight: 80)"},
    {"fc.anti_gravity_cutoff_hz", &hil::VirtualFcConfig::anti_gravity_cutoff_hz, 1, 50, "Hz",
     "PT2 on the throttle's speed that anti-gravity reads (Betaflight: 5)"},
    {"fc.anti_gravity_p_gain", &hil::VirtualFcConfig::anti_gravity_p_gain, 0, 250, "",
     "anti-gravity's boost of P (Betaflight: 100)"},
    {"fc.throttle_boost", &hil::VirtualFcConfig::throttle_boost, 0, 100, "",
     "tenths of the throttle's high-pass added to it (0 = off; Betaflight: 5)"},
    {"fc.throttle_smoothing", &hil::VirtualFcConfig::throttle_smoothing,
     "RC smoothing of the throttle: a PT3 whose cutoff follows the RC rate (Betaflight: on)"},
    {"fc.throttle_boost_cutoff_hz", &hil::VirtualFcConfig::throttle_boost_cutoff_hz, 1, 100, "Hz",
     "the throttle boost's high-pass cutoff (Betaflight: 15)"},
    {"fc.attitude_hz", &hil::VirtualFcConfig::attitude_hz, 1, 32000, "Hz",
     "attitude estimate updates (Betaflight in angle mode: acc rate / imu_process_denom 2); at "
     "most once per loop"},
    {"fc.level_lpf_hz", &hil::VirtualFcConfig::level_lpf_hz, 0, 1000, "Hz",
     "PT3 low-pass on angle mode's rate output (0 = off; Betaflight: 50)"},
    {"fc.rc_smoothing_hz", &hil::VirtualFcConfig::rc_smoothing_hz, 0, 500, "Hz",
     "setpoint smoothing cutoff (0 = off)"},
    {"fc.motor_idle", &hil::VirtualFcConfig::motor_idle, 0, 0.5, "",
     "armed idle output (dshot_idle_value 5.5 %)"},
    {"fc.airmode", &hil::VirtualFcConfig::airmode, "keep full mixer authority at zero throttle"},
};
constexpr FieldSetting<hil::SessionSpec> kSessionFields[] = {
    {"scenario.duration_s", &hil::SessionSpec::duration_s, 0.1, 36000, "s",
     "episode length (the paper: 45 s)"},
    {"scenario.pilot_hz", &hil::SessionSpec::pilot_hz, 1, 1000, "Hz",
     "pilot and RC rate; must divide the physics rate"},
    {"scenario.telemetry_hz", &hil::SessionSpec::telemetry_hz, 1, 1000, "Hz",
     "telemetry rows per second"},
    {"scenario.arm_at_s", &hil::SessionSpec::arm_at_s, 0, 10, "s",
     "AUX1 goes high (the FC arms) at this time"},
    {"scenario.deflection_limit_deg", &hil::SessionSpec::deflection_limit_deg, 1, 180, "deg",
     "tilt beyond this is a deflection event"},
    {"scenario.alignment_limit_deg", &hil::SessionSpec::alignment_limit_deg, 1, 180, "deg",
     "heading away from the start beyond this is an alignment event"},
};

}  // namespace

sim::AirframeSpec airframeSpecFrom(const Config& c) {
  sim::AirframeSpec s;
  bindFields<sim::AirframeSpec>(c, kAirframeFields, s);
  bindFields<sim::BatterySpec>(c, kBatteryFields, s.battery);
  bindFields<sim::VibrationSpec>(c, kVibrationFields, s.vibration);
  s.name = c.getString("airframe.name");
  return s;
}

sim::EnvironmentSpec environmentFrom(const Config& c) {
  sim::EnvironmentSpec e;
  bindFields<sim::ImuSpec>(c, kImuFields, e.imu);
  bindFields<sim::WindSpec>(c, kWindFields, e.wind);
  bindFields<sim::EnvironmentSpec>(c, kEnvironmentFields, e);
  bindFields<sim::BoundsSpec>(c, kBoundsFields, e.bounds);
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
  // auto where no command made it definite (resolveFcModel): the virtual FC's own personality
  f.model = c.getString("fc.model") == "inav" ? hil::FcModel::Inav : hil::FcModel::Betaflight;
  // each key written out, so that a test finds every key this reads
  f.pid[0] = {c.getDouble("fc.roll_p"), c.getDouble("fc.roll_i"), c.getDouble("fc.roll_d"),
              c.getDouble("fc.roll_f")};
  f.pid[1] = {c.getDouble("fc.pitch_p"), c.getDouble("fc.pitch_i"), c.getDouble("fc.pitch_d"),
              c.getDouble("fc.pitch_f")};
  f.pid[2] = {c.getDouble("fc.yaw_p"), c.getDouble("fc.yaw_i"), c.getDouble("fc.yaw_d"),
              c.getDouble("fc.yaw_f")};
  f.inav_pid[0] = {c.getDouble("fc.inav_roll_p"), c.getDouble("fc.inav_roll_i"),
                   c.getDouble("fc.inav_roll_d"), c.getDouble("fc.inav_roll_cd")};
  f.inav_pid[1] = {c.getDouble("fc.inav_pitch_p"), c.getDouble("fc.inav_pitch_i"),
                   c.getDouble("fc.inav_pitch_d"), c.getDouble("fc.inav_pitch_cd")};
  f.inav_pid[2] = {c.getDouble("fc.inav_yaw_p"), c.getDouble("fc.inav_yaw_i"),
                   c.getDouble("fc.inav_yaw_d"), c.getDouble("fc.inav_yaw_cd")};
  f.d_max = {c.getDouble("fc.roll_d_max"), c.getDouble("fc.pitch_d_max"), 0.0};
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

void appendSimSettings(std::vector<SettingSpec>& out) {
  appendFieldSettings<sim::AirframeSpec>(kAirframeFields, out);
  appendFieldSettings<sim::BatterySpec>(kBatteryFields, out);
  appendFieldSettings<sim::VibrationSpec>(kVibrationFields, out);
  appendFieldSettings<sim::ImuSpec>(kImuFields, out);
  appendFieldSettings<sim::WindSpec>(kWindFields, out);
  appendFieldSettings<sim::BoundsSpec>(kBoundsFields, out);
  appendFieldSettings<sim::EnvironmentSpec>(kEnvironmentFields, out);
  appendFieldSettings<sim::RandomizationSpec>(kRandomizationFields, out);
  appendFieldSettings<hil::VirtualFcConfig>(kFcFields, out);
  appendFieldSettings<hil::SessionSpec>(kSessionFields, out);
}

}  // namespace host
