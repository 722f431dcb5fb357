#include "neatpilot/hil/fc/stick_feedforward.hpp"

#include <algorithm>
#include <cmath>

namespace hil {
namespace {

// Betaflight's limits on the measured RC interval (about 15 Hz to 1 kHz)
constexpr double kMinIntervalS = 950e-6;
constexpr double kMaxIntervalS = 65e-3;
// feedforward_max_rate_limit: it is clipped as the setpoint nears the curve's maximum
constexpr double kMaxRateLimit = 90;

double pt1FromDelay(double delay_s, double dt_s) {
  return delay_s > 0 ? dt_s / (dt_s + delay_s) : 1.0;
}

}  // namespace

void stickFeedforwardOnFrame(const VirtualFcRuntime& rt, StickFeedforwardAxis& s, double rc_command,
                             double setpoint_dps, double max_rate_dps, double interval_s) {
  const auto& c = rt.config;
  const double interval = std::clamp(interval_s, kMinIntervalS, kMaxIntervalS);
  double rx_rate = 1.0 / interval;
  double rc_delta_abs = std::abs(rc_command - s.prev_rc_command);
  const bool duplicate = rc_delta_abs == 0;
  const double setpoint_delta = setpoint_dps - s.prev_setpoint_dps;
  s.prev_rc_command = rc_command;
  s.prev_setpoint_dps = setpoint_dps;

  double speed = 0;
  if (!duplicate) {
    // movement after a duplicate: the change spans both intervals
    if (s.prev_duplicate) rx_rate = 1.0 / (interval + s.prev_interval_s);
    speed = setpoint_delta * rx_rate;
  } else if (!s.prev_duplicate) {
    // the first duplicate after movement is taken for a lost update: extrapolate, unless the
    // stick is near its end
    if (std::abs(setpoint_dps) < 0.9 * max_rate_dps) {
      speed = s.prev_speed + s.prev_speed_delta;
      rc_delta_abs = s.prev_rc_delta_abs;
    }
  } else {
    s.prev_speed = 0;  // the stick rests: let the smoothed speed decay
  }
  s.prev_interval_s = interval;
  s.prev_duplicate = duplicate;

  const double jitter = std::min(1.0, ((rc_delta_abs + s.prev_rc_delta_abs) * 0.5 + 1.0) /
                                          (1.0 + c.feedforward_jitter_factor));
  s.prev_rc_delta_abs = rc_delta_abs;

  const double k = pt1FromDelay(rt.feedforward_smoothing_tau_s, interval);
  speed = s.speed_pt1 += k * (speed - s.speed_pt1);
  double speed_delta = speed - s.prev_speed;
  s.prev_speed = speed;
  speed_delta = s.delta_pt1 += k * (speed_delta - s.delta_pt1);
  s.prev_speed_delta = speed_delta;

  double ff = (speed + speed_delta * rx_rate * 0.001 * c.feedforward_boost) * jitter;
  if (ff * setpoint_dps > 0) {
    const double limit = (max_rate_dps - std::abs(setpoint_dps)) * kMaxRateLimit;
    ff = limit > 0 ? std::clamp(ff, -limit, limit) : 0.0;
  }
  // feedforward_averaging 2_POINT
  s.per_frame = 0.5 * (ff + s.prev_output);
  s.prev_output = ff;
}

}  // namespace hil
