// IMU model: an ideal accelerometer and gyro (specific force and body rates, SI, body FLU) plus
// white noise, turn-on bias, bias random walk, quantisation, range and sample rate.
// Noise figures follow the kalibr convention: per-sample sigma = density * sqrt(rate).
#pragma once

#include "neatpilot/sim/decimator.hpp"
#include "neatpilot/sim/frames.hpp"
#include "neatpilot/sim/rng.hpp"

namespace sim {

struct ImuSpec {
  double rate_hz = 1000;          // must divide the physics rate
  double gyro_noise_density = 0;  // rad/s/sqrt(Hz)
  double gyro_random_walk = 0;    // rad/s^2/sqrt(Hz)
  double gyro_bias_sigma = 0;     // rad/s, turn-on bias
  double acc_noise_density = 0;   // m/s^2/sqrt(Hz)
  double acc_random_walk = 0;     // m/s^3/sqrt(Hz)
  double acc_bias_sigma = 0;      // m/s^2
  double gyro_lsb_radps = 0;      // 0: no quantisation
  double acc_lsb_mps2 = 0;
  double gyro_range_radps = 34.9;  // 2000 deg/s
  double acc_range_mps2 = 156.9;   // 16 g
};

struct ImuSample {
  double time_s = 0;
  Vec3 specific_force_mps2{0, 0, 0};  // body FLU; +g on z at rest
  Vec3 gyro_radps{0, 0, 0};           // body FLU
};

/// The biases walk in steps of this period rather than every sample: a random walk's spread
/// depends only on the time elapsed, and its drift over hours does not care about 10 ms steps.
inline constexpr double kBiasWalkPeriodS = 0.01;

/// Per-episode IMU state: biases and the noise stream.
struct ImuState {
  Vec3 gyro_bias{0, 0, 0};
  Vec3 acc_bias{0, 0, 0};
  Decimator walk_clock;  // true on the samples at which the biases take a step
  Rng rng;
  ImuSample sample;
};

/// Draws the turn-on biases from the stream.
void initImu(const ImuSpec& spec, std::uint64_t seed, ImuState& state);

/// Measures truth into state.sample (noise, bias walk, quantisation, range).
void sampleImu(const ImuSpec& spec, double time_s, const Vec3& true_specific_force,
               const Vec3& true_rates, ImuState& state);

}  // namespace sim
