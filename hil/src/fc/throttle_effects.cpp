#include "neatpilot/hil/fc/throttle_effects.hpp"

#include <algorithm>
#include <cmath>

#include "neatpilot/hil/fc/flight_math.hpp"

namespace hil {
namespace {

// Betaflight moves the dynamic cutoffs at most every 5 ms, in steps of 1 % throttle
constexpr double kDynLpfMinIntervalS = 0.005;
constexpr double kDynLpfSteps = 100;

bool isDynamic(double min_hz, double max_hz) {
  return min_hz > 0 && max_hz > min_hz;
}

void updateAntiGravity(const VirtualFcRuntime& rt, ThrottleEffects& e, double throttle) {
  const double inverse = 1.0 - throttle;
  // the throttle's speed, weighted toward low throttle, more so while it rises
  double speed = std::abs(throttle - e.previous_throttle) * rt.config.loop_hz * inverse * inverse;
  if (throttle > e.previous_throttle) speed *= inverse * 0.5;
  e.previous_throttle = throttle;
  for (double& stage : e.anti_gravity_pt2) speed = stage += rt.anti_gravity_alpha * (speed - stage);
  e.anti_gravity = speed * rt.config.anti_gravity_gain;
}

void updateTpa(const VirtualFcRuntime& rt, ThrottleEffects& e, double throttle) {
  // the low TPA holds from power-on until the throttle first reaches its breakpoint
  double rate = 0;
  if (throttle >= rt.tpa_low_breakpoint || e.tpa_low_faded) {
    rate = rt.tpa_multiplier * std::max(throttle - rt.tpa_breakpoint, 0.0);
    e.tpa_low_faded = true;
  } else {
    rate = rt.tpa_low_multiplier * (rt.tpa_low_breakpoint - throttle);
  }
  e.tpa_factor = 1.0 - rate;
}

void updateDynamicLowpasses(const VirtualFcRuntime& rt, ThrottleEffects& e, double throttle,
                            double now_s) {
  const auto& c = rt.config;
  if (now_s - e.dyn_lpf_moved_s < kDynLpfMinIntervalS) return;
  const int step = static_cast<int>(std::lround(throttle * kDynLpfSteps));
  if (step == e.dyn_lpf_step) return;
  const double at = step / kDynLpfSteps;
  if (isDynamic(c.dterm_lpf_hz, c.dterm_lpf_dyn_max_hz)) {
    e.dterm_alpha = pt1Alpha(
        dynamicLowpassHz(at, c.dterm_lpf_hz, c.dterm_lpf_dyn_max_hz, c.dyn_lpf_expo), rt.dt_s);
  }
  if (isDynamic(c.gyro_lpf_hz, c.gyro_lpf_dyn_max_hz)) {
    e.gyro_alpha = pt1Alpha(
        dynamicLowpassHz(at, c.gyro_lpf_hz, c.gyro_lpf_dyn_max_hz, c.dyn_lpf_expo), rt.dt_s);
  }
  e.dyn_lpf_step = step;
  e.dyn_lpf_moved_s = now_s;
}

}  // namespace

ThrottleEffects initialThrottleEffects(const VirtualFcRuntime& rt) {
  ThrottleEffects e;
  e.dterm_alpha = rt.dterm_alpha;
  e.gyro_alpha = rt.gyro_alpha;
  return e;
}

double applyThrottleEffects(const VirtualFcRuntime& rt, ThrottleEffects& e, double throttle,
                            double now_s) {
  if (rt.config.model == FcModel::Inav) return throttle;  // INAV 9 defaults: none of them
  updateAntiGravity(rt, e, throttle);
  updateTpa(rt, e, throttle);
  updateDynamicLowpasses(rt, e, throttle, now_s);
  if (rt.throttle_boost <= 0) return throttle;
  const double high_pass =
      throttle - (e.boost_lpf += rt.throttle_boost_alpha * (throttle - e.boost_lpf));
  return std::clamp(throttle + rt.throttle_boost * high_pass, 0.0, 1.0);
}

}  // namespace hil
