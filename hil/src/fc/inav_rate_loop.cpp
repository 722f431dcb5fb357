#include "neatpilot/hil/fc/inav_rate_loop.hpp"

#include <algorithm>
#include <cmath>

namespace hil {
namespace {

constexpr double kKalmanVarianceScale = 0.67;
constexpr double kRelaxThresholdDps = 40;          // MC_ITERM_RELAX_SETPOINT_THRESHOLD
constexpr double kItermShareOfSum = 0.33;          // pid_iterm_limit_percent
constexpr double kDBoostMaxAtAcceleration = 7500;  // deg/s^2 of the gyro: full boost up

double kalmanUpdate(const VirtualFcRuntime& rt, InavKalmanAxis& k, double in, double setpoint) {
  // the window's mean and spread; each new deviation is taken from the mean before it
  const double deviation = (in - k.mean) * (in - k.mean);
  k.samples[k.next] = in;
  k.deviations[k.next] = deviation;
  k.sum += in;
  k.deviation_sum += deviation;
  k.next = (k.next + 1) % k.samples.size();
  k.sum -= k.samples[k.next];
  k.deviation_sum -= k.deviations[k.next];
  constexpr double n = InavKalmanAxis::kWindow;
  k.mean = k.sum / n;
  k.r = std::sqrt(std::max(0.0, k.deviation_sum / n)) * kKalmanVarianceScale;
  // predict with the last step's change, then correct
  k.x += k.x - k.last_x;
  k.last_x = k.x;
  if (k.last_x != 0) k.e = std::abs(1.0 - setpoint / k.last_x);
  k.p += rt.inav_kalman_q * k.e;
  const double gain = k.p / (k.p + k.r);
  k.x += gain * (in - k.x);
  k.p *= 1.0 - gain;
  return k.x;
}

double dBoost(const VirtualFcRuntime& rt, InavRateAxis& s, double target_dps, double gyro_dps) {
  const double loop_hz = rt.config.loop_hz;
  const double gyro_acceleration = std::abs(applyBiquad(
      rt.inav_d_boost_gyro, s.d_boost_gyro, (gyro_dps - s.previous_gyro_dps) * loop_hz));
  const double target_acceleration = std::abs(target_dps - s.previous_target_dps) * loop_hz;
  const auto& c = rt.config;
  // the quad shaken faster than asked: more D; asked to move fast: less
  const double boost =
      gyro_acceleration >= target_acceleration
          ? 1.0 + (c.inav_d_boost_max - 1.0) * gyro_acceleration / kDBoostMaxAtAcceleration
          : 1.0 + (c.inav_d_boost_min - 1.0) * target_acceleration /
                      rt.inav_d_boost_target_acceleration;
  s.d_boost += rt.inav_d_boost_alpha * (boost - s.d_boost);
  return std::clamp(s.d_boost, c.inav_d_boost_min, c.inav_d_boost_max);
}

}  // namespace

double inavGyroFilter(const VirtualFcRuntime& rt, InavGyroAxis& g, double gyro_dps,
                      double stick_rate_dps) {
  g.anti_alias += rt.inav_gyro_anti_alias_alpha * (gyro_dps - g.anti_alias);
  g.main += rt.inav_gyro_alpha * (g.anti_alias - g.main);
  if (rt.inav_kalman_q <= 0) return g.main;
  return kalmanUpdate(rt, g.kalman, g.main, stick_rate_dps);
}

double inavRatePidStep(const VirtualFcRuntime& rt, std::size_t axis, InavRateAxis& s,
                       double target_dps, double gyro_dps, double sum_limit, bool integrate) {
  const auto& k = rt.inav_pid[axis];
  const double loop_hz = rt.config.loop_hz;
  const double error = target_dps - gyro_dps;
  const double p = k.kp * error;
  double d = 0;
  if (k.kd > 0) {
    double delta = s.previous_gyro_dps - gyro_dps;  // on the measurement
    for (double& stage : s.dterm_pt2) delta = stage += rt.inav_dterm_alpha * (delta - stage);
    d = delta * k.kd * loop_hz * dBoost(rt, s, target_dps, gyro_dps);
  }
  double change = target_dps - s.previous_target_dps;
  for (double& stage : s.cd_pt3) change = stage += rt.inav_cd_alpha * (change - stage);
  const double cd = change * loop_hz * k.kcd;
  const double sum = p + d + s.iterm + cd;
  s.p = p;
  s.d = d;
  s.cd = cd;
  const double limited = std::clamp(sum, -sum_limit, sum_limit);
  double iterm_error = error;
  if (axis < 2) {  // relax on roll and pitch (mc_iterm_relax = RP)
    s.relax_lpf += rt.inav_relax_alpha * (target_dps - s.relax_lpf);
    iterm_error *= std::max(0.0, 1.0 - std::abs(target_dps - s.relax_lpf) / kRelaxThresholdDps);
  }
  if (integrate) {
    const double dt = rt.dt_s;
    s.iterm += iterm_error * k.ki * dt + (limited - sum) * k.kt * dt;
    const double bound = sum_limit * kItermShareOfSum;
    s.iterm = std::clamp(s.iterm, -bound, bound);
  } else {
    s.iterm = 0;
  }
  s.previous_target_dps = target_dps;
  s.previous_gyro_dps = gyro_dps;
  return limited;
}

}  // namespace hil
