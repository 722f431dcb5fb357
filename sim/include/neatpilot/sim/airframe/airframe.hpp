// Airframe: the spec as configured, and the model compiled from it (every derived constant
// computed once, never written by hand). The model is immutable and shared across threads.
#pragma once

#include <array>
#include <string>

#include "neatpilot/sim/frames.hpp"

namespace sim {

inline constexpr int kMotorCount = 4;

/// Normalised motor outputs as the FC's protocol maps them, 0..1, Betaflight order:
/// 1 rear-right, 2 front-right, 3 rear-left, 4 front-left (index 0..3).
using MotorCommand = std::array<double, kMotorCount>;

struct BatterySpec {
  bool enabled = false;  // off: the rotors see the nominal voltage throughout
  int cells = 4;         // lithium-polymer cells in series
  double capacity_ah = 5.0;
  double internal_resistance_ohm = 0.02;  // whole pack
  double full_cell_v = 4.2;
  double empty_cell_v = 3.3;
  double nominal_cell_v = 4.2;  // the voltage at which max_rotor_speed_radps holds
  double efficiency = 0.7;      // shaft power / electrical power
};

/// Rotor vibration on the IMU (sensors/vibration.hpp): off while both amplitudes are 0.
struct VibrationSpec {
  double acc_mps2 = 0;            // accelerometer amplitude of one rotor at full speed, 1x
  double gyro_dps = 0;            // gyro amplitude of one rotor at full speed, 1x
  double blade_pass_ratio = 0.5;  // the 2x harmonic's amplitude over the 1x's
  bool enabled() const { return acc_mps2 > 0 || gyro_dps > 0; }
};

struct AirframeSpec {
  std::string name = "unnamed";
  // the defaults are the x500 of configs/airframes/x500.ini, as in neatpilot's settings table
  double mass_kg = 2.0;
  Vec3 inertia_kgm2{0.02167, 0.02167, 0.04};  // principal moments about body x, y, z
  double rotor_x_m = 0.174;                   // rotor hub offsets from the centre of mass (Quad X)
  double rotor_y_m = 0.174;
  double rotor_z_m = 0.0;
  bool props_out = false;                  // false: Betaflight's default "props in" spin directions
  double thrust_coefficient = 8.54858e-6;  // N / (rad/s)^2
  double torque_coefficient = 1.367773e-7;       // N m / (rad/s)^2, yaw reaction
  double max_rotor_speed_radps = 1000;           // at command 1 and nominal voltage
  double motor_tau_up_s = 0.0125;                // first-order lag while speeding up
  double motor_tau_down_s = 0.025;               // and while slowing down
  double rotor_drag_coefficient = 8.06428e-5;    // N / (m/s) / (rad/s): in-plane drag per rotor
  Vec3 body_drag_coefficient{0.03, 0.03, 0.06};  // N / (m/s)^2 per body axis, quadratic
  Vec3 collision_box_m{0.5, 0.5, 0.2};           // full extents of the collision box
  BatterySpec battery;
  VibrationSpec vibration;
};

struct AirframeModel {
  AirframeSpec spec;
  double dt_s = 0.001;
  Vec3 inertia_inverse;
  std::array<Vec3, kMotorCount> rotor_position_m;  // body FLU
  std::array<double, kMotorCount> spin;  // +1 counter-clockwise seen from above, -1 clockwise
  double lag_alpha_up = 1;               // 1 - exp(-dt / tau)
  double lag_alpha_down = 1;
  double weight_n = 0;
  double hover_rotor_speed_radps = 0;  // each rotor, level, still air, nominal voltage
  double hover_command = 0;            // the motor command that gives it
  double max_thrust_n = 0;             // all rotors at command 1
  double thrust_to_weight = 0;
  double nominal_voltage_v = 0;
};

/// Throws std::invalid_argument naming the first bad field (non-positive mass, inertia, ...,
/// or too little thrust to hover).
AirframeModel compileAirframe(const AirframeSpec& spec, double dt_s);

}  // namespace sim
