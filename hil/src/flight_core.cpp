#include "neatpilot/hil/flight_core.hpp"

#include <algorithm>
#include <cmath>

#include "neatpilot/sim/units.hpp"

namespace hil {
namespace {

using sim::kRadToDeg;

// Betaflight's rxfail defaults in AUTO mode: sticks centred, throttle low; AUX channels hold
double failsafeValue(std::size_t channel, double last_valid, int rx_min_us) {
  if (channel == kThrottle) return rx_min_us;
  if (channel < kAux1) return 1500.0;
  return last_valid;
}

}  // namespace

FlightCore::FlightCore(const VirtualFcRuntime& runtime) : rt_(runtime) {
  reset();
}

void FlightCore::setArmRange(int min_us, int max_us) {
  arm_min_us_ = min_us;
  arm_max_us_ = max_us;
}

void FlightCore::reset() {
  estimator_.reset();
  arm_min_us_ = rt_.config.arm_min_us;
  arm_max_us_ = rt_.config.arm_max_us;
  msp_arming_disabled_ = false;
  received_.fill(0);
  channels_ = {1500, 1500, 1500, 1000, 1000, 1000, 1000, 1000};
  last_valid_ = channels_;
  invalid_since_.fill(-1);
  last_frame_s_ = -1e9;
  rx_good_since_s_ = -1e9;
  rx_lost_since_s_ = 0;
  rx_lost_ = true;
  failsafe_stage2_ = false;
  armed_ = false;
  arm_switch_latched_ = false;
  arming_flags_ = arming_block::kCalibrating | arming_block::kRxFailsafe;
  gyro_sum_.setZero();
  acc_sum_.setZero();
  sensor_samples_ = 0;
  attitude_updates_ = 0;
  attitude_euler_ = {};
  attitude_deg_.fill(0);
  up_z_ = 1;
  curve_input_.fill(0);
  curve_dps_.fill(0);
  smoothed_setpoint_dps_.fill(0);
  level_pt3_ = {};
  previous_setpoint_.fill(0);
  iterm_.fill(0);
  dterm_gyro_.fill(0);
  mixer_in_ = {};
  motors_.fill(0);
  last_update_s_ = 0;
}

void FlightCore::receiveRc(std::span<const std::uint16_t> raw, double now_s) {
  // AETR transmitter order onto internal R, P, Y, T, AUX1..
  auto at = [&](std::size_t i) { return i < raw.size() ? static_cast<double>(raw[i]) : 0.0; };
  received_[kRoll] = at(0);
  received_[kPitch] = at(1);
  received_[kThrottle] = at(2);
  received_[kYaw] = at(3);
  for (std::size_t c = kAux1; c < kChannels; ++c) received_[c] = at(c);
  last_frame_s_ = now_s;
}

void FlightCore::setSensors(const sim::Vec3& gyro_radps, const sim::Vec3& acc_mps2) {
  gyro_radps_ = gyro_radps;
  acc_mps2_ = acc_mps2;
}

void FlightCore::processRc(double now_s) {
  const auto& c = rt_.config;
  const bool frame_fresh = now_s - last_frame_s_ <= c.rx_loss_s;
  bool flight_channels_valid = frame_fresh;
  for (std::size_t ch = 0; ch < kChannels; ++ch) {
    const double v = received_[ch];
    const bool valid = frame_fresh && v >= c.rx_min_us && v <= c.rx_max_us;
    if (valid) {
      invalid_since_[ch] = -1;
      last_valid_[ch] = v;
      channels_[ch] = v;
      continue;
    }
    if (invalid_since_[ch] < 0) invalid_since_[ch] = now_s;  // became invalid now
    // an invalid channel keeps its last value for a while, then takes its failsafe value
    const bool expired = now_s - invalid_since_[ch] > c.invalid_hold_s || !frame_fresh;
    channels_[ch] = expired ? failsafeValue(ch, last_valid_[ch], c.rx_min_us) : last_valid_[ch];
    if (ch <= kThrottle && expired) flight_channels_valid = false;
  }
  if (!flight_channels_valid) {
    if (!rx_lost_) rx_lost_since_s_ = now_s;
    rx_lost_ = true;
    rx_good_since_s_ = -1e9;
  } else {
    if (rx_lost_) rx_good_since_s_ = now_s;
    rx_lost_ = false;
  }
  // stage 2 (procedure DROP): a lost link while armed disarms after the failsafe delay
  if (rx_lost_ && armed_ && now_s - rx_lost_since_s_ >= c.failsafe_delay_s) {
    failsafe_stage2_ = true;
    disarm();
  }
  if (!rx_lost_ && now_s - rx_good_since_s_ >= c.failsafe_recovery_s) failsafe_stage2_ = false;
}

void FlightCore::disarm() {
  armed_ = false;
  arm_switch_latched_ = true;  // the switch must go low before the next arm
  iterm_.fill(0);
}

void FlightCore::updateArming(double now_s) {
  const auto& c = rt_.config;
  std::uint32_t flags = 0;
  if (now_s < c.calibration_s) flags |= arming_block::kCalibrating;
  if (rx_lost_ || now_s - rx_good_since_s_ < c.failsafe_recovery_s)
    flags |= arming_block::kRxFailsafe;
  if (failsafe_stage2_) flags |= arming_block::kFailsafe;
  if (msp_arming_disabled_) flags |= arming_block::kMsp;
  if (!armed_) {
    if (channels_[kThrottle] >= c.mincheck_us) flags |= arming_block::kThrottle;
    if (up_z_ < rt_.small_angle_cos) flags |= arming_block::kAngle;
  }
  const double aux1 = channels_[kAux1];
  const bool switch_high = aux1 >= arm_min_us_ && aux1 <= arm_max_us_;
  if (!armed_) {
    if (!switch_high) {
      arm_switch_latched_ = false;
    } else if (flags != 0) {
      arm_switch_latched_ = true;  // raised while blocked: must be cycled
    } else if (!arm_switch_latched_) {
      armed_ = true;
      iterm_.fill(0);
    }
  } else if (!switch_high) {
    armed_ = false;
    iterm_.fill(0);
  }
  if (arm_switch_latched_ && !armed_) flags |= arming_block::kArmSwitch;
  arming_flags_ = flags;
}

void FlightCore::updateAttitude() {
  const auto& c = rt_.config;
  const double n = std::max(1, sensor_samples_);
  estimator_.update(gyro_sum_ / n, acc_sum_ / n, armed_ ? c.estimator_kp : c.estimator_kp_disarmed,
                    rt_.dt_s * rt_.attitude_every);
  gyro_sum_.setZero();
  acc_sum_.setZero();
  sensor_samples_ = 0;
  ++attitude_updates_;
  attitude_euler_ = eulerFromQuatApprox(estimator_.attitude());
  attitude_deg_ = {attitude_euler_.roll_rad * kRadToDeg, attitude_euler_.pitch_rad * kRadToDeg};
  // tilt compared as a cosine: no acos per update
  up_z_ = (estimator_.attitude() * sim::Vec3::UnitZ()).z();
}

std::array<double, 3> FlightCore::setpointsDps() {
  const auto& c = rt_.config;
  // as Betaflight: the rate curve on each new stick value, then the setpoint smoothed; the
  // curve is evaluated again only when its input changes
  const double deflection[3] = {stickDeflection(channels_[kRoll]),
                                stickDeflection(channels_[kPitch]),
                                stickDeflection(channels_[kYaw])};
  for (std::size_t a = 0; a < 3; ++a) {
    if (deflection[a] != curve_input_[a]) {
      curve_input_[a] = deflection[a];
      curve_dps_[a] = actualRate(c.rates[a], deflection[a]);
    }
    smoothed_setpoint_dps_[a] += rt_.rc_smooth_alpha * (curve_dps_[a] - smoothed_setpoint_dps_[a]);
  }
  std::array<double, 3> sp{};
  if (c.mode == FlightMode::Angle) {
    // self-level: the stick commands an angle (the acro curve normalised, as Betaflight 4.5);
    // the angle error commands a rate
    for (std::size_t a = 0; a < 2; ++a) {
      const double target = c.angle_limit_deg * smoothed_setpoint_dps_[a] / rt_.full_rate_dps[a];
      // the PT3 smooths the attitude's steps (it updates slower than the loop) and RC steps
      double rate = (target - attitude_deg_[a]) * rt_.level_gain;
      for (double& stage : level_pt3_[a]) rate = stage += rt_.level_alpha * (rate - stage);
      sp[a] = rate;
    }
  } else {
    for (std::size_t a = 0; a < 2; ++a) sp[a] = smoothed_setpoint_dps_[a];
  }
  // yaw stick right turns the nose right: clockwise, negative about FLU z
  sp[2] = -smoothed_setpoint_dps_[2];
  return sp;
}

void FlightCore::update(double now_s) {
  const auto& c = rt_.config;
  const double dt = rt_.dt_s;
  last_update_s_ = now_s;
  processRc(now_s);
  gyro_sum_ += gyro_radps_;
  acc_sum_ += acc_mps2_;
  if (++sensor_samples_ >= rt_.attitude_every) updateAttitude();
  updateArming(now_s);

  const auto sp = setpointsDps();
  const double throttle = throttleFromRc(channels_[kThrottle], c.mincheck_us);
  double sums[3];
  for (std::size_t a = 0; a < 3; ++a) {
    const double gyro_dps = gyro_radps_[static_cast<Eigen::Index>(a)] * kRadToDeg;
    const auto& k = rt_.pid[a];
    const double error = sp[a] - gyro_dps;
    // the I term winds only while armed, and not at zero throttle without airmode
    if (armed_ && (c.airmode || throttle > 0.0)) {
      iterm_[a] = std::clamp(iterm_[a] + k.ki * error * dt, -c.iterm_limit, c.iterm_limit);
    } else {
      iterm_[a] = 0;
    }
    const double previous = dterm_gyro_[a];
    dterm_gyro_[a] += rt_.dterm_alpha * (gyro_dps - dterm_gyro_[a]);
    const double d = -k.kd * (dterm_gyro_[a] - previous) * c.loop_hz;  // on measurement
    const double f = k.kf * (sp[a] - previous_setpoint_[a]) * c.loop_hz;
    previous_setpoint_[a] = sp[a];
    const double limit = a == 2 ? c.pidsum_limit_yaw : c.pidsum_limit;
    sums[a] = std::clamp(k.kp * error + iterm_[a] + d + f, -limit, limit);
  }
  mixer_in_ = {sums[0] / 1000.0, sums[1] / 1000.0, sums[2] / 1000.0, throttle};
  if (armed_) {
    motors_ = mixQuadX(mixer_in_, c.motor_idle, c.airmode);
  } else {
    motors_.fill(0);
  }
}

}  // namespace hil
