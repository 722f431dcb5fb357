// Per-episode state of one simulated quad: plain data, owned by the episode. The ODE body is the
// integrator; this mirror of its state is the ground truth that fitness, logs and the IMU read.
#pragma once

#include <array>
#include <cstdint>

#include "neatpilot/sim/airframe/airframe.hpp"
#include "neatpilot/sim/decimator.hpp"
#include "neatpilot/sim/sensors/imu_model.hpp"
#include "neatpilot/sim/sensors/vibration.hpp"
#include "neatpilot/sim/wind.hpp"

namespace sim {

struct BatteryState {
  double state_of_charge = 1.0;  // 0..1
  double voltage_v = 0;
  double current_a = 0;
};

/// Contact bounces shorter than this are part of the same touchdown.
inline constexpr double kTouchdownDebounceS = 0.02;

/// Contact and boundary events, reported without stopping the simulation.
struct ContactEvents {
  bool on_ground = false;               // touching the ground after this step
  std::uint32_t ground_touchdowns = 0;  // contacts after at least kTouchdownDebounceS airborne
  double airborne_s = 0;                // time since the last ground contact
  double max_impact_speed_mps = 0;      // fastest vertical speed at a touchdown
  bool out_of_bounds = false;           // outside the bounding box after this step
  std::uint32_t boundary_exits = 0;     // transitions out of the box
};

struct SimState {
  // truth, world ENU / body FLU; written by the integrate stage
  double time_s = 0;
  Vec3 position_m{0, 0, 0};
  Vec3 velocity_mps{0, 0, 0};
  Quat attitude = Quat::Identity();      // body to world
  Vec3 angular_velocity_radps{0, 0, 0};  // body
  Vec3 acceleration_mps2{0, 0, 0};       // world, over the last step
  // actuators; written by the rotor stage
  MotorCommand motor_command{};
  std::array<double, kMotorCount> rotor_speed_radps{};
  BatteryState battery;
  // environment and sensors
  Vec3 wind_mps{0, 0, 0};
  WindState wind;
  ImuState imu;
  VibrationState vibration;
  ContactEvents events;
  // divergence is data, not an exception: the state froze at the last finite step
  bool diverged = false;
  std::uint64_t steps = 0;
  Decimator imu_clock;  // true on the steps that take an IMU sample
};

}  // namespace sim
