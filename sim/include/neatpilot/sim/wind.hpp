// Wind: a constant mean plus gusts. The gust model is the first-order (Dryden-like) Gauss-Markov
// process per world axis: g' = -g / tau + sigma * sqrt(2 / tau) * w(t), discretised exactly, so
// the gust has standard deviation sigma and correlation time tau (Dryden's L / V).
#pragma once

#include "neatpilot/sim/frames.hpp"
#include "neatpilot/sim/rng.hpp"

namespace sim {

struct WindSpec {
  Vec3 mean_mps{0, 0, 0};  // world ENU; wind blowing toward +x pushes the body toward +x
  double gust_sigma_mps = 0;
  double gust_tau_s = 2.0;
};

struct WindState {
  Vec3 gust_mps{0, 0, 0};
  Rng rng;
};

void initWind(const WindSpec& spec, std::uint64_t seed, WindState& state);
/// Advances the gust by dt and returns the total wind (world frame).
Vec3 stepWind(const WindSpec& spec, double dt_s, WindState& state);

}  // namespace sim
