#include "neatpilot/sim/airframe/randomization.hpp"

#include <algorithm>
#include <cmath>

#include "neatpilot/sim/rng.hpp"

namespace sim {

EpisodeVariation randomizeEpisode(const AirframeModel& nominal, const ImuSpec& imu,
                                  const WindSpec& wind, const RandomizationSpec& r,
                                  std::uint64_t episode_seed) {
  if (!r.enabled) return {nominal, imu, wind};
  Rng rng(deriveSeed(episode_seed, {kStreamRandomize}));
  auto spread = [&](double fraction) { return 1.0 + rng.uniform(-fraction, fraction); };
  AirframeSpec s = nominal.spec;
  s.mass_kg *= spread(r.mass_fraction);
  for (int i = 0; i < 3; ++i) s.inertia_kgm2[i] *= spread(r.inertia_fraction);
  // a flat frame has Izz close to Ixx + Iyy; spreading each moment alone can break the triangle
  // inequality that every rigid body keeps, so the largest moment is capped at the other two
  int largest = 0;
  for (int i = 1; i < 3; ++i) {
    if (s.inertia_kgm2[i] > s.inertia_kgm2[largest]) largest = i;
  }
  const double others = s.inertia_kgm2[(largest + 1) % 3] + s.inertia_kgm2[(largest + 2) % 3];
  s.inertia_kgm2[largest] = std::min(s.inertia_kgm2[largest], others);
  s.thrust_coefficient *= spread(r.thrust_fraction);
  s.torque_coefficient *= spread(r.torque_fraction);
  const double tau = spread(r.motor_tau_fraction);
  s.motor_tau_up_s *= tau;
  s.motor_tau_down_s *= tau;
  EpisodeVariation v{compileAirframe(s, nominal.dt_s), imu, wind};
  const double bias = 1.0 + rng.uniform(0.0, r.imu_bias_scale);
  v.imu.gyro_bias_sigma *= bias;
  v.imu.acc_bias_sigma *= bias;
  const double speed = rng.uniform(0.0, r.wind_speed_mps);
  const double heading = rng.uniform(0.0, 2.0 * kPi);
  v.wind.mean_mps += Vec3(speed * std::cos(heading), speed * std::sin(heading), 0.0);
  return v;
}

}  // namespace sim
