#include "neatpilot/sim/sensors/imu_model.hpp"

#include <algorithm>
#include <cmath>

namespace sim {
namespace {

double quantize(double v, double lsb) {
  return lsb > 0.0 ? std::nearbyint(v / lsb) * lsb : v;
}

int samplesPerWalkStep(const ImuSpec& spec) {
  return std::max(1, static_cast<int>(std::lround(spec.rate_hz * kBiasWalkPeriodS)));
}

void walk(Vec3& bias, double sigma, Rng& rng) {
  if (sigma <= 0.0) return;
  for (int i = 0; i < 3; ++i) bias[i] += sigma * rng.normal();
}

Vec3 measure(const Vec3& truth, const Vec3& bias, double sigma, double lsb, double range,
             Rng& rng) {
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    double v = truth[i] + bias[i];
    if (sigma > 0.0) v += sigma * rng.normal();
    out[i] = std::clamp(quantize(v, lsb), -range, range);
  }
  return out;
}

}  // namespace

void initImu(const ImuSpec& spec, std::uint64_t seed, ImuState& state) {
  state.rng.reseed(seed);
  for (int i = 0; i < 3; ++i) {
    state.gyro_bias[i] =
        spec.gyro_bias_sigma > 0.0 ? spec.gyro_bias_sigma * state.rng.normal() : 0.0;
    state.acc_bias[i] = spec.acc_bias_sigma > 0.0 ? spec.acc_bias_sigma * state.rng.normal() : 0.0;
  }
  const int every = samplesPerWalkStep(spec);
  state.walk_clock = Decimator(every, every);
  state.sample = ImuSample{};
}

void sampleImu(const ImuSpec& spec, double time_s, const Vec3& true_specific_force,
               const Vec3& true_rates, ImuState& state) {
  if (state.walk_clock.tick()) {
    const double sqrt_step_s = std::sqrt(state.walk_clock.every() / spec.rate_hz);
    walk(state.gyro_bias, spec.gyro_random_walk * sqrt_step_s, state.rng);
    walk(state.acc_bias, spec.acc_random_walk * sqrt_step_s, state.rng);
  }
  const double sqrt_rate = std::sqrt(spec.rate_hz);
  state.sample.time_s = time_s;
  state.sample.gyro_radps =
      measure(true_rates, state.gyro_bias, spec.gyro_noise_density * sqrt_rate, spec.gyro_lsb_radps,
              spec.gyro_range_radps, state.rng);
  state.sample.specific_force_mps2 =
      measure(true_specific_force, state.acc_bias, spec.acc_noise_density * sqrt_rate,
              spec.acc_lsb_mps2, spec.acc_range_mps2, state.rng);
}

}  // namespace sim
