// The flight core's three decisions as plain state and pure functions, each testable alone: the
// receiver's validity and failsafe, arming, and one axis of the rate PID. FlightCore calls them
// in Betaflight's order each loop; nothing here has a clock or I/O of its own. Defined in the
// header, so that the loop inlines them as it did when they were the core's own.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include "neatpilot/hil/fc/fc_config.hpp"

namespace hil {

/// Arming-disable bits in Betaflight's numbering, so MSP_STATUS decodes with the usual names.
namespace arming_block {
inline constexpr std::uint32_t kFailsafe = 1u << 1;
inline constexpr std::uint32_t kRxFailsafe = 1u << 2;
inline constexpr std::uint32_t kThrottle = 1u << 7;
inline constexpr std::uint32_t kAngle = 1u << 8;
inline constexpr std::uint32_t kCalibrating = 1u << 12;
inline constexpr std::uint32_t kMsp = 1u << 16;
inline constexpr std::uint32_t kArmSwitch = 1u << 29;
inline constexpr std::uint8_t kFlagCount = 30;
}  // namespace arming_block

/// Channel functions in Betaflight's internal order.
enum Channel : std::size_t { kRoll = 0, kPitch = 1, kYaw = 2, kThrottle = 3, kAux1 = 4 };
inline constexpr std::size_t kChannels = 8;
using Channels = std::array<double, kChannels>;

/// The receiver as the loop sees it; a default one is the power-on state (no RC yet).
struct RxState {
  Channels received{};                                                // last frame, internal order
  Channels channels{1500, 1500, 1500, 1000, 1000, 1000, 1000, 1000};  // what the loop uses
  Channels last_valid{1500, 1500, 1500, 1000, 1000, 1000, 1000, 1000};
  Channels invalid_since{-1, -1, -1, -1, -1, -1, -1, -1};  // when each became invalid (-1 valid)
  double last_frame_s = -1e9;
  double rx_good_since_s = -1e9;
  double rx_lost_since_s = 0;
  bool rx_lost = true;
  bool failsafe_stage2 = false;
};

/// Stores one MSP_SET_RAW_RC frame (AETR transmitter order; channels not sent read 0, invalid).
void receiveRcFrame(RxState& rx, const std::uint16_t* raw_aetr, std::size_t count, double now_s);

/// Validity and failsafe at `now_s`: an invalid channel holds its last value for invalid_hold_s,
/// then takes its failsafe value (sticks centred, throttle low, AUX held); no frame for
/// rx_loss_s loses the link. Returns true when stage 2 (drop) begins now while `armed`: the
/// caller disarms.
bool updateRx(const VirtualFcConfig& c, RxState& rx, bool armed, double now_s);

struct ArmingState {
  bool armed = false;
  bool switch_latched = false;  // raised while blocked, or force-disarmed: must be cycled
  bool msp_disabled = false;    // MSP_SET_ARMING_DISABLED
  std::uint32_t flags = arming_block::kCalibrating | arming_block::kRxFailsafe;
};

/// What blocks arming now (without the switch's own flag).
std::uint32_t armingBlockers(const VirtualFcConfig& c, const RxState& rx, const ArmingState& a,
                             double up_z, double small_angle_cos, double now_s);

/// The arm switch against the blockers: arms on a clean rise, disarms when lowered, latches
/// when raised while blocked. Returns true when `armed` changed (the caller clears the I term).
bool updateArmSwitch(ArmingState& a, std::uint32_t blockers, bool switch_high);

struct RatePidAxis {
  double iterm = 0;
  double dterm_lpf1 = 0;      // the D term's first low-pass of the gyro
  double dterm_gyro_dps = 0;  // after its second: what the D term differentiates
  double previous_setpoint_dps = 0;
  double relax_lpf = 0;  // I-term relax: the setpoint's low-pass
  std::array<double, 2> d_max_range{};
  std::array<double, 2> d_max_lowpass{};
  double p = 0, d = 0, f = 0;  // the last loop's terms (with iterm): what a flight log shows
};

/// What the loop gives one axis's PID beside its own state (Betaflight works the throttle's
/// parts out once per loop, in the mixer of the loop before).
struct RatePidContext {
  double sum_limit = 500;
  bool integrate = false;          // else the I term is reset
  bool feedforward = true;         // the PID's F on the setpoint's change
  double dterm_alpha = 1;          // D-term low-pass 1 at its cutoff now
  double d_scale = 1;              // TPA's factor on D
  double d_max_ratio = 1;          // D-max over D: 1, no boost
  double relax_threshold_dps = 0;  // I-term relax: the setpoint's high-pass that stops I; 0 off
  double anti_gravity = 0;         // the throttle's smoothed speed times the gain (0 on yaw)
};

/// One axis of the rate PID at the loop rate: P on the error (anti-gravity boosts it), I on the
/// relaxed error while integrating, D on the twice low-passed measurement (D-max boosts it, TPA
/// scales it), F on the setpoint's change when asked; the sum clamped to +-sum_limit.
/// Betaflight's scaled gains; the result is in its PID-sum units.
double ratePidStep(const AxisCoefficients& k, RatePidAxis& s, double setpoint_dps, double gyro_dps,
                   const RatePidContext& ctx, const VirtualFcRuntime& rt);

// defined here so that the loop inlines them: they run every FC loop
namespace fc_steps_detail {

// Betaflight's rxfail defaults in AUTO mode: sticks centred, throttle low; AUX channels hold
inline double failsafeValue(std::size_t channel, double last_valid, int rx_min_us) {
  if (channel == kThrottle) return rx_min_us;
  if (channel < kAux1) return 1500.0;
  return last_valid;
}

// anti-gravity's share of the throttle's speed added to Ki (Betaflight's ANTIGRAVITY_KI)
inline constexpr double kAntiGravityKi = 0.34;

// D-max: the larger of the gyro's and the setpoint's acceleration raises D toward its maximum
inline double dMaxMultiplier(RatePidAxis& s, double delta, double setpoint_speed,
                             const RatePidContext& ctx, const VirtualFcRuntime& rt) {
  double range = delta;
  for (double& stage : s.d_max_range) range = stage += rt.d_max_range_alpha * (range - stage);
  const double boost = std::max(std::abs(range) * rt.d_max_gyro_gain,
                                std::abs(setpoint_speed) * rt.d_max_setpoint_gain);
  double m = 1.0 + (ctx.d_max_ratio - 1.0) * boost;
  for (double& stage : s.d_max_lowpass) m = stage += rt.d_max_lowpass_alpha * (m - stage);
  return std::min(m, ctx.d_max_ratio);
}

}  // namespace fc_steps_detail

inline void receiveRcFrame(RxState& rx, const std::uint16_t* raw, std::size_t count, double now_s) {
  // AETR transmitter order onto internal R, P, Y, T, AUX1..
  auto at = [&](std::size_t i) { return i < count ? static_cast<double>(raw[i]) : 0.0; };
  rx.received[kRoll] = at(0);
  rx.received[kPitch] = at(1);
  rx.received[kThrottle] = at(2);
  rx.received[kYaw] = at(3);
  for (std::size_t ch = kAux1; ch < kChannels; ++ch) rx.received[ch] = at(ch);
  rx.last_frame_s = now_s;
}

inline bool updateRx(const VirtualFcConfig& c, RxState& rx, bool armed, double now_s) {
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
    rx.channels[ch] = expired ? fc_steps_detail::failsafeValue(ch, rx.last_valid[ch], c.rx_min_us)
                              : rx.last_valid[ch];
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

inline std::uint32_t armingBlockers(const VirtualFcConfig& c, const RxState& rx,
                                    const ArmingState& a, double up_z, double small_angle_cos,
                                    double now_s) {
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

inline bool updateArmSwitch(ArmingState& a, std::uint32_t blockers, bool switch_high) {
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

inline double ratePidStep(const AxisCoefficients& k, RatePidAxis& s, double setpoint_dps,
                          double gyro_dps, const RatePidContext& ctx, const VirtualFcRuntime& rt) {
  const auto& c = rt.config;
  const double error = setpoint_dps - gyro_dps;
  double iterm_error = error;
  if (ctx.relax_threshold_dps > 0 && rt.relax_alpha > 0) {
    s.relax_lpf += rt.relax_alpha * (setpoint_dps - s.relax_lpf);
    const double high_pass = std::abs(setpoint_dps - s.relax_lpf);
    iterm_error *= std::max(0.0, 1.0 - high_pass / ctx.relax_threshold_dps);
  }
  if (ctx.integrate) {
    s.iterm = std::clamp(s.iterm + (k.ki + ctx.anti_gravity * fc_steps_detail::kAntiGravityKi) *
                                       iterm_error * rt.dt_s,
                         -c.iterm_limit, c.iterm_limit);
  } else {
    s.iterm = 0;
  }
  const double previous = s.dterm_gyro_dps;
  s.dterm_lpf1 += ctx.dterm_alpha * (gyro_dps - s.dterm_lpf1);
  s.dterm_gyro_dps += rt.dterm_lpf2_alpha * (s.dterm_lpf1 - s.dterm_gyro_dps);
  const double delta = -(s.dterm_gyro_dps - previous) * c.loop_hz;  // on measurement
  const double setpoint_speed =
      ctx.feedforward ? (setpoint_dps - s.previous_setpoint_dps) * c.loop_hz : 0.0;
  s.previous_setpoint_dps = setpoint_dps;
  double d = k.kd * delta * ctx.d_scale;
  if (ctx.d_max_ratio > 1) d *= fc_steps_detail::dMaxMultiplier(s, delta, setpoint_speed, ctx, rt);
  double p = k.kp * error;
  if (ctx.anti_gravity > 0) {
    // weaker while the axis turns fast: half at 100 deg/s
    p *= 1.0 +
         ctx.anti_gravity / std::max(std::abs(setpoint_dps) / 50.0, 1.0) * rt.anti_gravity_p_gain;
  }
  const double f = k.kf * setpoint_speed;
  s.p = p;
  s.d = d;
  s.f = f;
  return std::clamp(p + s.iterm + d + f, -ctx.sum_limit, ctx.sum_limit);
}

}  // namespace hil
