#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "neatpilot/hil/fc/fc_config.hpp"
#include "neatpilot/hil/fc/flight_math.hpp"
#include "neatpilot/sim/frames.hpp"
#include "neatpilot/sim/units.hpp"

namespace hil {
namespace {

// Betaflight's D-max constants (pid_init.c): the PT2 cutoffs on the D's input and on the boost,
// and the gains per unit of gyro or setpoint acceleration
constexpr double kDMaxRangeHz = 85;
constexpr double kDMaxLowpassHz = 35;
constexpr double kDMaxGainFactor = 0.00008;
constexpr double kAntiGravityKp = 0.0034;

// the rate loop's parts beyond the PID; fc.model = inav leaves them at their neutral values
void compileRateLoopExtras(const VirtualFcConfig& c, VirtualFcRuntime& rt) {
  if (c.tpa_breakpoint_us < 1000 || c.tpa_breakpoint_us > 2000 || c.tpa_low_breakpoint_us < 1000 ||
      c.tpa_low_breakpoint_us > c.tpa_breakpoint_us) {
    throw std::invalid_argument(
        "fc.tpa_low_breakpoint_us .. fc.tpa_breakpoint_us must lie within 1000 .. 2000 in order");
  }
  rt.dterm_alpha = pt1Alpha(c.dterm_lpf_hz, rt.dt_s);
  if (c.model == FcModel::Inav) return;
  rt.dterm_lpf2_alpha = pt1Alpha(c.dterm_lpf2_hz, rt.dt_s);
  rt.gyro_alpha = pt1Alpha(c.gyro_lpf_hz, rt.dt_s);
  rt.gyro_lpf2_alpha = pt1Alpha(c.gyro_lpf2_hz, rt.dt_s);
  for (std::size_t a = 0; a < 3; ++a) {
    const double d = c.pid[a].d;
    rt.d_max_ratio[a] = d > 0 && c.d_max[a] > d ? c.d_max[a] / d : 1.0;
  }
  rt.d_max_gyro_gain = kDMaxGainFactor * c.d_max_gain / kDMaxLowpassHz;
  rt.d_max_setpoint_gain = kDMaxGainFactor * c.d_max_advance / kDMaxLowpassHz;
  rt.d_max_range_alpha = pt2Alpha(kDMaxRangeHz, rt.dt_s);
  rt.d_max_lowpass_alpha = pt2Alpha(kDMaxLowpassHz, rt.dt_s);
  rt.tpa_breakpoint = std::min((c.tpa_breakpoint_us - 1000) / 1000.0, 0.99);
  rt.tpa_multiplier = c.tpa_rate / 100.0 / (1.0 - rt.tpa_breakpoint);
  rt.tpa_low_breakpoint =
      std::clamp((c.tpa_low_breakpoint_us - 1000) / 1000.0, 0.01, rt.tpa_breakpoint);
  rt.tpa_low_multiplier = c.tpa_low_rate / (100.0 * rt.tpa_low_breakpoint);
  rt.relax_alpha = c.iterm_relax_cutoff_hz > 0 ? pt1Alpha(c.iterm_relax_cutoff_hz, rt.dt_s) : 0;
  rt.anti_gravity_alpha = pt2Alpha(c.anti_gravity_cutoff_hz, rt.dt_s);
  rt.anti_gravity_p_gain = c.anti_gravity_p_gain / 100.0 * kAntiGravityKp;
  rt.throttle_boost = c.throttle_boost / 10.0;
  rt.throttle_boost_alpha = pt1Alpha(c.throttle_boost_cutoff_hz, rt.dt_s);
}

// INAV's scale from its integer gains (flight/pid.h) and its fixed constants (flight/pid.c)
constexpr double kInavP = 31, kInavI = 4, kInavD = 1905, kInavCd = 7270;
constexpr double kInavControlDerivativeHz = 30;  // PT3 on the rate target's change
constexpr double kInavRelaxHz = 15;              // mc_iterm_relax_cutoff
constexpr double kInavDBoostLowpassHz = 7;
constexpr double kInavDBoostGyroHz = 80;  // d_boost_gyro_delta_lpf_hz

void compileInavRateLoop(const VirtualFcConfig& c, VirtualFcRuntime& rt) {
  rt.inav_rate_loop = c.model == FcModel::Inav && c.inav_rate_loop;
  if (!rt.inav_rate_loop) return;
  if (!(c.inav_d_boost_min <= 1 && c.inav_d_boost_max >= 1)) {
    throw std::invalid_argument(
        "fc.inav_d_boost_min must be at most 1, fc.inav_d_boost_max at least 1");
  }
  for (std::size_t a = 0; a < 3; ++a) {
    auto& k = rt.inav_pid[a];
    const auto& g = c.inav_pid[a];
    k.kp = g.p / kInavP;
    k.ki = g.i / kInavI;
    k.kd = g.d / kInavD;
    k.kcd = g.f / kInavCd;
    // INAV's back-calculation gain, where P and I make it finite
    k.kt = k.kp > 0 && k.ki > 0 ? 2.0 / (k.kp / k.ki + k.kd / k.kp) : 0.0;
  }
  if (!(c.inav_looptime_us >= 125 && c.inav_looptime_us <= 10000)) {
    throw std::invalid_argument("fc.inav_looptime_us must be within 125 .. 10000");
  }
  const bool hitl = c.inav_hitl_period_ms > 0;
  rt.inav_gyro_anti_alias_alpha = hitl ? 1.0 : pt1Alpha(c.inav_gyro_anti_alias_hz, rt.dt_s);
  double gyro_hz = c.inav_gyro_lpf_hz;
  if (hitl && gyro_hz > 0) {
    // one pass per sample at the loop's coefficient: the cutoff of a PT1 with that coefficient
    // at the sample period
    const double loop_s = c.inav_looptime_us * 1e-6;
    const double period_s = std::max(c.inav_hitl_period_ms * 1e-3, loop_s);
    const double a = pt1Alpha(gyro_hz, loop_s);
    gyro_hz = 1.0 / (2.0 * sim::kPi * period_s * (1.0 - a) / a);
  }
  rt.inav_gyro_alpha = pt1Alpha(gyro_hz, rt.dt_s);
  rt.inav_kalman_q = c.inav_kalman_q * 0.03;
  rt.inav_dterm_alpha = pt2Alpha(c.inav_dterm_lpf_hz, rt.dt_s);
  rt.inav_cd_alpha = pt3Alpha(kInavControlDerivativeHz, rt.dt_s);
  rt.inav_relax_alpha = pt1Alpha(kInavRelaxHz, rt.dt_s);
  rt.inav_d_boost_alpha = pt1Alpha(kInavDBoostLowpassHz, rt.dt_s);
  rt.inav_d_boost_gyro = biquadLowpass(kInavDBoostGyroHz, c.loop_hz);
  // INAV: the stabilised rate (tens of deg/s) times 100
  rt.inav_d_boost_target_acceleration = c.inav_max_rate_dps * 10.0;
}

}  // namespace

VirtualFcRuntime compileFcConfig(const VirtualFcConfig& c) {
  if (!(c.loop_hz >= 10 && c.loop_hz <= 32000))
    throw std::invalid_argument("fc.loop_hz must be within 10 .. 32000");
  if (!(c.motor_idle >= 0 && c.motor_idle < 0.5))
    throw std::invalid_argument("fc.motor_idle must be within 0 .. 0.5");
  if (c.arm_min_us >= c.arm_max_us)
    throw std::invalid_argument("fc.arm_min_us must be below fc.arm_max_us");
  if (!(c.attitude_hz >= 1)) throw std::invalid_argument("fc.attitude_hz must be at least 1");
  VirtualFcRuntime rt;
  rt.config = c;
  rt.dt_s = 1.0 / c.loop_hz;
  for (std::size_t a = 0; a < 3; ++a) {
    // Betaflight's scale factors from integer gains to per-deg/s coefficients (pid.h)
    rt.pid[a] = {0.032029 * c.pid[a].p, 0.244381 * c.pid[a].i, 0.000529 * c.pid[a].d,
                 0.013754 * c.pid[a].f / 100.0};
  }
  rt.rc_smooth_alpha = pt1Alpha(c.rc_smoothing_hz, rt.dt_s);
  rt.level_gain = c.level_p / 10.0;
  rt.attitude_every = std::max(1, static_cast<int>(std::lround(c.loop_hz / c.attitude_hz)));
  rt.small_angle_cos = std::cos(c.small_angle_deg * sim::kPi / 180.0);
  rt.level_alpha = c.level_lpf_hz > 0 ? pt3Alpha(c.level_lpf_hz, rt.dt_s) : 1.0;
  for (std::size_t a = 0; a < 3; ++a) rt.full_rate_dps[a] = actualRate(c.rates[a], 1.0);
  if (c.angle_feedforward_smoothing_ms > 0) {
    rt.angle_feedforward_alpha =
        pt3Alpha(1000.0 / (2.0 * sim::kPi * c.angle_feedforward_smoothing_ms), rt.dt_s);
  }
  // Betaflight normalises the smooth factor to a 250 Hz link: the PT1's delay in seconds
  const double smooth = std::clamp(c.feedforward_smooth_factor / 100.0, 0.0, 0.99);
  rt.feedforward_smoothing_tau_s = (smooth / 250.0) / (1.0 - smooth);
  rt.feedforward_rc_cutoff_factor = 1.5 / (1.0 + c.rc_smoothing_auto_factor / 10.0);
  compileRateLoopExtras(c, rt);
  compileInavRateLoop(c, rt);
  rt.inav_level_gain = c.inav_level_p / 6.56;
  rt.inav_estimator = c.model == FcModel::Inav && c.inav_estimator;
  auto& g = rt.inav_estimator_gains;
  g.kp = c.inav_ahrs_dcm_kp / 10000.0;
  g.ki = c.inav_ahrs_dcm_ki / 10000.0;
  g.acc_ignore_rate_dps = c.inav_ahrs_acc_ignore_rate_dps;
  g.acc_ignore_slope_dps = c.inav_ahrs_acc_ignore_slope_dps;
  // INAV bounds the drift by 2 deg/s times the mean of the acc's and the compass's kp (its
  // compass kp keeps its default, 0.2, without a compass)
  g.drift_limit_radps = 2.0 * sim::kDegToRad * (g.kp + 0.2) / 2.0;
  rt.inav_level_alpha = pt1Alpha(c.inav_level_lpf_hz, rt.dt_s);
  return rt;
}

}  // namespace hil
