// Rotor vibration as the IMU feels it. Each rotor's imbalance shakes the frame once per turn
// (1x) and its blades' thrust ripple twice per turn (2x, the blade pass of a two-blade prop);
// both forces grow with the square of the rotor's speed. The shaking reaches the sensors only:
// the rigid body that the physics integrates does not feel it, as a frame's flex is far
// above the bandwidth of its flight.
//
// Accelerometer: 1x in the rotor plane (the imbalance turns with the rotor), 2x along the
// shaft. Gyro: roll and pitch from both harmonics acting at the rotor's arm, yaw from the
// in-plane 1x force across the arm. Amplitudes are those of one rotor at full speed.
#pragma once

#include <array>

#include "neatpilot/sim/airframe/airframe.hpp"

namespace sim {

/// Each rotor's phase, advanced with its speed: per-episode state.
struct VibrationState {
  std::array<double, kMotorCount> phase_rad{};
};

/// The rotors' starting phases: the same every episode.
void initVibration(VibrationState& state);

/// Turns each rotor's phase by its speed over dt_s.
void advanceVibration(const std::array<double, kMotorCount>& rotor_speed_radps, double dt_s,
                      VibrationState& state);

struct VibrationSample {
  Vec3 specific_force_mps2{0, 0, 0};  // body FLU, added to what the accelerometer measures
  Vec3 rates_radps{0, 0, 0};          // body FLU, added to what the gyro measures
};

/// What the rotors' vibration adds to the IMU's reading now (zero when the spec is off).
VibrationSample vibrationAt(const AirframeModel& model,
                            const std::array<double, kMotorCount>& rotor_speed_radps,
                            const VibrationState& state);

}  // namespace sim
