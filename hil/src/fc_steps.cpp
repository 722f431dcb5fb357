#include "neatpilot/hil/fc_steps.hpp"

#include <algorithm>

namespace hil {
namespace {

// Betaflight's rxfail defaults in AUTO mode: sticks centred, throttle low; AUX channels hold
double failsafeValue(std::size_t channel, double last_valid, int rx_min_us) {
  if (channel == kThrottle) return rx_min_us;
  if (channel < kAux1) return 1500.0;
  return last_valid;
}

}  // namespace

void receiveRcFrame(RxState& rx, const std::uint16_t* raw, std::size_t count, double now_s) {
  // AETR transmitter order onto internal R, P, Y, T, AUX1..
  auto at = [&](std::size_t i) { return i < count ? static_cast<double>(raw[i]) : 0.0; };
  rx.received[kRoll] = at(0);
  rx.received[kPitch] = at(1);
  rx.received[kThrottle] = at(2);
  rx.received[kYaw] = at(3);
  for (std::size_t ch = kAux1; ch < kChannels; ++ch) rx.received[ch] = at(ch);
  rx.last_frame_s = now_s;
}

bool updateRx(const VirtualFcConfig& c, RxState& rx, bool armed, double now_s) {
  const bool frame_fresh = now_s - rx.last_frame_s <= c.rx_loss_s;
  bool flight_channels_valid = frame_fresh;
  for (std::size_t ch = 0; ch < kChannels; ++ch) {
    const double v = rx.received[ch];
    const bool valid = frame_fresh && v >= c.rx_min_us && v <= c.rx_max_us;
    if (valid) {
      rx.invalid_since[ch] = -1;
      rx.last_valid[ch] = v;
      rx.channels[ch] = v;
      continue;
    }
    if (rx.invalid_since[ch] < 0) rx.invalid_since[ch] = now_s;  // became invalid now
    const bool expired = now_s - rx.invalid_since[ch] > c.invalid_hold_s || !frame_fresh;
    rx.channels[ch] =
        expired ? failsafeValue(ch, rx.last_valid[ch], c.rx_min_us) : rx.last_valid[ch];
    if (ch <= kThrottle && expired) flight_channels_valid = false;
  }
  if (!flight_channels_valid) {
    if (!rx.rx_lost) rx.rx_lost_since_s = now_s;
    rx.rx_lost = true;
    rx.rx_good_since_s = -1e9;
  } else {
    if (rx.rx_lost) rx.rx_good_since_s = now_s;
    rx.rx_lost = false;
  }
  // stage 2 (procedure DROP): a lost link while armed disarms after the failsafe delay
  bool drop = false;
  if (rx.rx_lost && armed && now_s - rx.rx_lost_since_s >= c.failsafe_delay_s) {
    rx.failsafe_stage2 = true;
    drop = true;
  }
  if (!rx.rx_lost && now_s - rx.rx_good_since_s >= c.failsafe_recovery_s) {
    rx.failsafe_stage2 = false;
  }
  return drop;
}

std::uint32_t armingBlockers(const VirtualFcConfig& c, const RxState& rx, const ArmingState& a,
                             double up_z, double small_angle_cos, double now_s) {
  std::uint32_t flags = 0;
  if (now_s < c.calibration_s) flags |= arming_block::kCalibrating;
  if (rx.rx_lost || now_s - rx.rx_good_since_s < c.failsafe_recovery_s) {
    flags |= arming_block::kRxFailsafe;
  }
  if (rx.failsafe_stage2) flags |= arming_block::kFailsafe;
  if (a.msp_disabled) flags |= arming_block::kMsp;
  if (!a.armed) {
    if (rx.channels[kThrottle] >= c.mincheck_us) flags |= arming_block::kThrottle;
    if (up_z < small_angle_cos) flags |= arming_block::kAngle;
  }
  return flags;
}

bool updateArmSwitch(ArmingState& a, std::uint32_t blockers, bool switch_high) {
  const bool was_armed = a.armed;
  if (!a.armed) {
    if (!switch_high) {
      a.switch_latched = false;
    } else if (blockers != 0) {
      a.switch_latched = true;  // raised while blocked: must be cycled
    } else if (!a.switch_latched) {
      a.armed = true;
    }
  } else if (!switch_high) {
    a.armed = false;
  }
  a.flags = blockers | (a.switch_latched && !a.armed ? arming_block::kArmSwitch : 0u);
  return a.armed != was_armed;
}

double ratePidStep(const AxisCoefficients& k, RatePidAxis& s, double setpoint_dps, double gyro_dps,
                   bool integrate, const VirtualFcRuntime& rt, double sum_limit) {
  const auto& c = rt.config;
  const double error = setpoint_dps - gyro_dps;
  if (integrate) {
    s.iterm = std::clamp(s.iterm + k.ki * error * rt.dt_s, -c.iterm_limit, c.iterm_limit);
  } else {
    s.iterm = 0;
  }
  const double previous = s.dterm_gyro_dps;
  s.dterm_gyro_dps += rt.dterm_alpha * (gyro_dps - s.dterm_gyro_dps);
  const double d = -k.kd * (s.dterm_gyro_dps - previous) * c.loop_hz;  // on measurement
  const double f = k.kf * (setpoint_dps - s.previous_setpoint_dps) * c.loop_hz;
  s.previous_setpoint_dps = setpoint_dps;
  return std::clamp(k.kp * error + s.iterm + d + f, -sum_limit, sum_limit);
}

}  // namespace hil
