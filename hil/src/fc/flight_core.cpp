#include "neatpilot/hil/fc/flight_core.hpp"

#include <algorithm>
#include <cmath>

#include "neatpilot/sim/units.hpp"

namespace hil {
namespace {

using sim::kRadToDeg;

// I-term relax's setpoint high-pass that stops the I term (a fifth of it in angle mode)
constexpr double kItermRelaxThresholdDps = 40;
// INAV's estimator gains are ten times as high while disarmed this long after boot
constexpr double kInavFastGainsS = 20;

}  // namespace

FlightCore::FlightCore(const VirtualFcRuntime& runtime) : rt_(runtime) {
  reset();
}

void FlightCore::setArmRange(int min_us, int max_us) {
  st_.arm_min_us = min_us;
  st_.arm_max_us = max_us;
}

void FlightCore::reset() {
  estimator_.reset();
  inav_estimator_.reset();
  st_ = FlightCoreState{};
  st_.throttle_effects = initialThrottleEffects(rt_);
  setArmRange(rt_.config.arm_min_us, rt_.config.arm_max_us);
}

void FlightCore::receiveRc(std::span<const std::uint16_t> raw, double now_s) {
  receiveRcFrame(st_.rx, raw.data(), raw.size(), now_s);
  if (st_.rc_frame_s >= 0) st_.rc_interval_s = now_s - st_.rc_frame_s;
  st_.rc_frame_s = now_s;
  st_.rc_frame_new = true;
}

void FlightCore::setSensors(const sim::Vec3& gyro_radps, const sim::Vec3& acc_mps2) {
  gyro_radps_ = gyro_radps;
  acc_mps2_ = acc_mps2;
}

void FlightCore::disarm() {
  st_.arming.armed = false;
  st_.arming.switch_latched = true;  // the switch must go low before the next arm
  for (auto& axis : st_.pid) axis.iterm = 0;
  for (auto& axis : st_.inav_pid) axis.iterm = 0;
}

void FlightCore::updateAttitude() {
  const auto& c = rt_.config;
  const double n = std::max(1, st_.sensor_samples);
  const double dt_s = rt_.dt_s * rt_.attitude_every;
  if (rt_.inav_estimator) {
    const bool fast = !st_.arming.armed && st_.last_update_s < kInavFastGainsS;
    inav_estimator_.update(st_.gyro_sum / n, st_.acc_sum / n, rt_.inav_estimator_gains,
                           st_.arming.armed, fast, dt_s);
  } else {
    estimator_.update(st_.gyro_sum / n, st_.acc_sum / n,
                      st_.arming.armed ? c.estimator_kp : c.estimator_kp_disarmed, dt_s);
  }
  st_.gyro_sum.setZero();
  st_.acc_sum.setZero();
  st_.sensor_samples = 0;
  ++st_.attitude_updates;
  st_.attitude_euler = eulerFromQuatApprox(attitude());
  st_.attitude_deg = {st_.attitude_euler.roll_rad * kRadToDeg,
                      st_.attitude_euler.pitch_rad * kRadToDeg};
  // tilt compared as a cosine: no acos per update
  st_.up_z = (attitude() * sim::Vec3::UnitZ()).z();
}

std::array<double, 3> FlightCore::setpointsDps() {
  const auto& c = rt_.config;
  const auto& ch = st_.rx.channels;
  // as Betaflight: the rate curve on each new stick value, then the setpoint smoothed; the
  // curve is evaluated again only when its input changes
  const double deflection[3] = {stickDeflection(ch[kRoll]), stickDeflection(ch[kPitch]),
                                stickDeflection(ch[kYaw])};
  for (std::size_t a = 0; a < 3; ++a) {
    if (deflection[a] != st_.curve_input[a]) {
      st_.curve_input[a] = deflection[a];
      st_.curve_dps[a] = acroRateDps(c, a, deflection[a]);
    }
    st_.smoothed_setpoint_dps[a] +=
        rt_.rc_smooth_alpha * (st_.curve_dps[a] - st_.smoothed_setpoint_dps[a]);
  }
  std::array<double, 3> sp{};
  if (c.mode == FlightMode::Angle && c.model == FcModel::Inav) {
    for (std::size_t a = 0; a < 2; ++a) sp[a] = inavLevelRate(a, deflection[a]);
  } else if (c.mode == FlightMode::Angle) {
    betaflightLevelRates(deflection, sp);
  } else {
    for (std::size_t a = 0; a < 2; ++a) sp[a] = st_.smoothed_setpoint_dps[a];
  }
  // yaw stick right turns the nose right: clockwise, negative about FLU z
  sp[2] = -st_.smoothed_setpoint_dps[2];
  if (rt_.inav_rate_loop) {
    // INAV's Kalman reads the sticks' rate target, angle mode's level loop or not
    for (std::size_t a = 0; a < 2; ++a) {
      st_.inav_stick_rate_dps[a] =
          c.mode == FlightMode::Angle
              ? angleTargetDeg(c, a, deflection[a]) / c.angle_limit_deg * c.inav_max_rate_dps
              : sp[a];
    }
    st_.inav_stick_rate_dps[2] = sp[2];
  }
  st_.rc_frame_new = false;
  return sp;
}

// self-level as Betaflight 4.5 on: the stick commands an angle (the acro curve normalised), the
// angle error commands a rate, and the stick's angle speed joins it (its feedforward)
void FlightCore::betaflightLevelRates(const double (&deflection)[3], std::array<double, 3>& sp) {
  const auto& c = rt_.config;
  if (st_.rc_frame_new && c.level_f > 0) {
    // Betaflight's RC smoothing cutoff follows the RC rate, 15 Hz at the least
    const double rc_hz = 1.0 / std::max(st_.rc_interval_s, 1e-3);
    st_.rc_ff_alpha = pt3Alpha(std::max(15.0, rc_hz * rt_.feedforward_rc_cutoff_factor), rt_.dt_s);
    for (std::size_t a = 0; a < 2; ++a) {
      stickFeedforwardOnFrame(rt_, st_.stick_ff[a], deflection[a] * 500.0, st_.curve_dps[a],
                              rt_.full_rate_dps[a], st_.rc_interval_s);
    }
  }
  for (std::size_t a = 0; a < 2; ++a) {
    const double target = c.angle_limit_deg * st_.smoothed_setpoint_dps[a] / rt_.full_rate_dps[a];
    double rate = (target - st_.attitude_deg[a]) * rt_.level_gain;
    if (c.level_f > 0) {
      rate += angleFeedforwardDps(rt_, st_.stick_ff[a], st_.rc_ff_alpha, rt_.full_rate_dps[a]);
    }
    // the PT3 smooths the attitude's steps (it updates slower than the loop) and RC steps
    for (double& stage : st_.level_pt3[a]) rate = stage += rt_.level_alpha * (rate - stage);
    sp[a] = rate;
  }
}

// self-level as INAV's pidLevel: the stick's tilt through rc_expo's curve, the angle error times
// the level gain, clamped to the stabilised rate and low-passed; no stick feedforward
double FlightCore::inavLevelRate(std::size_t a, double deflection) {
  const auto& c = rt_.config;
  auto& target = st_.inav_target_deg[a];
  target += rt_.rc_smooth_alpha * (angleTargetDeg(c, a, deflection) - target);
  const double rate = std::clamp((target - st_.attitude_deg[a]) * rt_.inav_level_gain,
                                 -c.inav_max_rate_dps, c.inav_max_rate_dps);
  return st_.inav_level_pt1[a] += rt_.inav_level_alpha * (rate - st_.inav_level_pt1[a]);
}

// Betaflight's RC smoothing of the throttle: a PT3 at the RC rate's share, 15 Hz at the least
double FlightCore::smoothThrottle(double throttle) {
  const auto& c = rt_.config;
  if (!c.throttle_smoothing || c.model != FcModel::Betaflight) return throttle;
  if (st_.rc_frame_new) {
    const double rc_hz = 1.0 / std::max(st_.rc_interval_s, 1e-3);
    st_.throttle_alpha =
        pt3Alpha(std::max(15.0, rc_hz * rt_.feedforward_rc_cutoff_factor), rt_.dt_s);
  }
  for (double& stage : st_.throttle_pt3)
    throttle = stage += st_.throttle_alpha * (throttle - stage);
  return throttle;
}

void FlightCore::update(double now_s) {
  const auto& c = rt_.config;
  st_.last_update_s = now_s;
  if (updateRx(c, st_.rx, st_.arming.armed, now_s)) disarm();
  // the gyro's low-passes: the PID and the attitude estimate read the filtered rate
  auto& lpf = st_.gyro_lpf;
  if (rt_.inav_rate_loop) {
    for (Eigen::Index a = 0; a < 3; ++a) {
      const auto i = static_cast<std::size_t>(a);
      lpf[1][a] = inavGyroFilter(rt_, st_.inav_gyro[i], gyro_radps_[a] * kRadToDeg,
                                 st_.inav_stick_rate_dps[i]) /
                  kRadToDeg;
    }
  } else {
    lpf[0] += st_.throttle_effects.gyro_alpha * (gyro_radps_ - lpf[0]);
    lpf[1] += rt_.gyro_lpf2_alpha * (lpf[0] - lpf[1]);
  }
  st_.gyro_sum += lpf[1];
  st_.acc_sum += acc_mps2_;
  if (++st_.sensor_samples >= rt_.attitude_every) updateAttitude();

  const std::uint32_t blockers =
      armingBlockers(c, st_.rx, st_.arming, st_.up_z, rt_.small_angle_cos, now_s);
  const double aux1 = st_.rx.channels[kAux1];
  const bool switch_high = aux1 >= st_.arm_min_us && aux1 <= st_.arm_max_us;
  if (updateArmSwitch(st_.arming, blockers, switch_high)) {
    for (auto& axis : st_.pid) axis.iterm = 0;
    for (auto& axis : st_.inav_pid) axis.iterm = 0;
  }

  const double throttle = throttleFromRc(st_.rx.channels[kThrottle], c.mincheck_us);
  const double smoothed_throttle = smoothThrottle(throttle);
  const auto sp = setpointsDps();
  st_.setpoint_dps = sp;
  // the I term winds only while armed, and not at zero throttle without airmode
  const bool integrate = st_.arming.armed && (c.airmode || throttle > 0.0);
  const auto& effects = st_.throttle_effects;  // from the previous loop's mixer, as Betaflight's
  const bool angle = c.mode == FlightMode::Angle;
  double sums[3];
  for (std::size_t a = 0; a < 3; ++a) {
    const double gyro_dps = st_.gyro_lpf[1][static_cast<Eigen::Index>(a)] * kRadToDeg;
    const double sum_limit = a == 2 ? c.pidsum_limit_yaw : c.pidsum_limit;
    if (rt_.inav_rate_loop) {
      sums[a] = inavRatePidStep(rt_, a, st_.inav_pid[a], sp[a], gyro_dps, sum_limit, integrate);
      continue;
    }
    RatePidContext ctx;
    ctx.sum_limit = sum_limit;
    ctx.integrate = integrate;
    // Betaflight 4.5 on: angle mode's axes get their feedforward from the stick, not the rate PID
    ctx.feedforward = a == 2 || !angle || c.angle_rate_feedforward || c.model == FcModel::Inav;
    ctx.dterm_alpha = effects.dterm_alpha;
    ctx.d_scale = effects.tpa_factor;
    ctx.d_max_ratio = rt_.d_max_ratio[a];
    if (a < 2) {
      ctx.relax_threshold_dps = angle ? kItermRelaxThresholdDps * 0.2 : kItermRelaxThresholdDps;
      ctx.anti_gravity = effects.anti_gravity;
    }
    sums[a] = ratePidStep(rt_.pid[a], st_.pid[a], sp[a], gyro_dps, ctx, rt_);
  }
  const double boosted = applyThrottleEffects(rt_, st_.throttle_effects, smoothed_throttle, now_s);
  st_.mixer_in = {sums[0] / 1000.0, sums[1] / 1000.0, sums[2] / 1000.0, boosted};
  if (st_.arming.armed) {
    st_.motors = mixQuadX(st_.mixer_in, c.motor_idle, c.airmode);
  } else {
    st_.motors.fill(0);
  }
}

}  // namespace hil
