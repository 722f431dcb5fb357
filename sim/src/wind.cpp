#include "neatpilot/sim/wind.hpp"

#include <cmath>

namespace sim {

void initWind(const WindSpec& spec, std::uint64_t seed, WindState& state) {
  state.rng.reseed(seed);
  // start from the stationary distribution so the first seconds are not calmer than the rest
  for (int i = 0; i < 3; ++i) {
    state.gust_mps[i] = spec.gust_sigma_mps > 0.0 ? spec.gust_sigma_mps * state.rng.normal() : 0.0;
  }
}

Vec3 stepWind(const WindSpec& spec, double dt_s, WindState& state) {
  if (spec.gust_sigma_mps > 0.0) {
    const double decay = std::exp(-dt_s / spec.gust_tau_s);
    const double scale = spec.gust_sigma_mps * std::sqrt(1.0 - decay * decay);
    for (int i = 0; i < 3; ++i)
      state.gust_mps[i] = decay * state.gust_mps[i] + scale * state.rng.normal();
  }
  return spec.mean_mps + state.gust_mps;
}

}  // namespace sim
