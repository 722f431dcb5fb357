// Angle mode's stick feedforward as Betaflight 4.5 and later compute it (rc.c, pidLevel): the
// speed of the stick's setpoint from one RC frame to the next (a duplicate frame extrapolated
// once, then zero), smoothed, plus a share of its change, attenuated for small stick steps and
// averaged over two frames; then smoothed at the loop rate, twice.
#pragma once

#include <array>

#include "neatpilot/hil/fc/fc_config.hpp"

namespace hil {

/// One axis's memory between RC frames and loops.
struct StickFeedforwardAxis {
  double prev_rc_command = 0;
  double prev_setpoint_dps = 0;
  double prev_speed = 0;        // smoothed setpoint speed, deg/s^2
  double prev_speed_delta = 0;  // its smoothed change per frame
  double prev_rc_delta_abs = 0;
  double prev_interval_s = 0;
  bool prev_duplicate = false;
  double speed_pt1 = 0;
  double delta_pt1 = 0;
  double prev_output = 0;             // for the two-frame average
  double per_frame = 0;               // the last frame's feedforward, deg/s^2
  std::array<double, 3> rc_pt3{};     // per_frame smoothed at the RC cutoff, every loop
  std::array<double, 3> angle_pt3{};  // angle mode's share, smoothed again
};

/// A new RC frame on a roll or pitch axis: the stick as Betaflight's rcCommand (-500 .. 500),
/// its rate-curve setpoint, the curve's full-stick rate and the time since the last frame.
void stickFeedforwardOnFrame(const VirtualFcRuntime& rt, StickFeedforwardAxis& s, double rc_command,
                             double setpoint_dps, double max_rate_dps, double interval_s);

/// Every loop: angle mode's feedforward in deg/s of rate, from the last frame's value through
/// the RC PT3 (`rc_alpha`, from the RC rate) and the angle feedforward's PT3.
inline double angleFeedforwardDps(const VirtualFcRuntime& rt, StickFeedforwardAxis& s,
                                  double rc_alpha, double max_rate_dps) {
  double v = s.per_frame;
  for (double& stage : s.rc_pt3) v = stage += rc_alpha * (v - stage);
  v *= rt.config.angle_limit_deg * rt.config.level_f / 100.0 / max_rate_dps;
  for (double& stage : s.angle_pt3) v = stage += rt.angle_feedforward_alpha * (v - stage);
  return v;
}

}  // namespace hil
