// What the throttle does to the rate loop, as Betaflight's mixer works it out each loop for the
// next one: TPA's factor on D, anti-gravity's input, the dynamic low-passes' cutoffs, and the
// throttle boost on the throttle itself.
#pragma once

#include <array>

#include "neatpilot/hil/fc/fc_config.hpp"

namespace hil {

struct ThrottleEffects {
  double previous_throttle = 0;
  std::array<double, 2> anti_gravity_pt2{};
  double anti_gravity = 0;  // the throttle's smoothed speed times anti_gravity_gain
  double tpa_factor = 1;    // D's share now
  bool tpa_low_faded = false;
  double boost_lpf = 0;
  int dyn_lpf_step = -1;  // the throttle in percent when the cutoffs last moved
  double dyn_lpf_moved_s = -1e9;
  double dterm_alpha = 1;  // the first low-passes' coefficients now
  double gyro_alpha = 1;
};

/// Power-on: the low-passes at their static (or minimum) cutoffs.
ThrottleEffects initialThrottleEffects(const VirtualFcRuntime& rt);

/// One loop's throttle (0..1, as the mixer has it before the boost): updates the effects the next
/// loop's PID reads and returns the boosted throttle.
double applyThrottleEffects(const VirtualFcRuntime& rt, ThrottleEffects& e, double throttle,
                            double now_s);

}  // namespace hil
