// Domain randomisation: a per-episode spread of the airframe, IMU biases and wind, drawn from
// the episode seed. Off by default; the nominal model is returned unchanged then.
#pragma once

#include <cstdint>

#include "neatpilot/sim/airframe/airframe.hpp"
#include "neatpilot/sim/sensors/imu_model.hpp"
#include "neatpilot/sim/wind.hpp"

namespace sim {

struct RandomizationSpec {
  bool enabled = false;
  double mass_fraction = 0;     // mass scaled by 1 + U(-f, f)
  double inertia_fraction = 0;  // each principal moment likewise
  double thrust_fraction = 0;   // thrust coefficient
  double torque_fraction = 0;   // torque coefficient
  double motor_tau_fraction = 0;
  double imu_bias_scale = 0;  // turn-on bias sigmas scaled by 1 + U(0, s)
  double wind_speed_mps = 0;  // extra mean wind, random horizontal direction, speed U(0, s)
};

struct EpisodeVariation {
  AirframeModel model;
  ImuSpec imu;
  WindSpec wind;
};

EpisodeVariation randomizeEpisode(const AirframeModel& nominal, const ImuSpec& imu,
                                  const WindSpec& wind, const RandomizationSpec& spec,
                                  std::uint64_t episode_seed);

}  // namespace sim
