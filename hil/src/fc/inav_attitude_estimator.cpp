#include "neatpilot/hil/fc/inav_attitude_estimator.hpp"

#include <algorithm>
#include <cmath>

#include "neatpilot/hil/fc/attitude_estimator.hpp"
#include "neatpilot/sim/units.hpp"

namespace hil {
namespace {

using sim::kDegToRad;
constexpr double kNearnessWidth = 0.2;  // 0.8 .. 1.2 g mostly trusted (MAX_ACC_NEARNESS)
constexpr double kSpinLimitRadps = 20 * kDegToRad;  // no drift learning above this rate
constexpr double kRateLowpassHz = 3;                // IMU_ROTATION_LPF
constexpr double kFastGainScale = 10;

double accNearnessWeight(double acc_norm_mps2) {
  const double off = acc_norm_mps2 / sim::kStandardGravity - 1.0;
  return std::exp(-off * off / (2.0 * kNearnessWidth * kNearnessWidth));
}

double rateIgnoreWeight(const InavEstimatorGains& g, double rate_radps) {
  if (g.acc_ignore_rate_dps <= 0) return 1.0;
  if (g.acc_ignore_slope_dps > 0) {
    const double lo = (g.acc_ignore_rate_dps - g.acc_ignore_slope_dps) * kDegToRad;
    const double hi = (g.acc_ignore_rate_dps + g.acc_ignore_slope_dps) * kDegToRad;
    return 1.0 - (std::clamp(rate_radps, lo, hi) - lo) / (hi - lo);
  }
  return rate_radps > g.acc_ignore_rate_dps * kDegToRad ? 0.0 : 1.0;
}

}  // namespace

void InavAttitudeEstimator::reset(const sim::Quat& q) {
  q_ = q;
  drift_.setZero();
  rate_lowpass_.setZero();
}

void InavAttitudeEstimator::update(const sim::Vec3& gyro, const sim::Vec3& acc,
                                   const InavEstimatorGains& g, bool armed, bool fast_gains,
                                   double dt) {
  const double rc = 1.0 / (2.0 * sim::kPi * kRateLowpassHz);
  rate_lowpass_ += dt / (rc + dt) * (gyro - rate_lowpass_);
  const double acc_norm = acc.norm();
  double weight = (fast_gains ? kFastGainScale : 1.0) * accNearnessWeight(acc_norm);
  if (armed) weight *= rateIgnoreWeight(g, rate_lowpass_.norm());

  sim::Vec3 w = gyro;
  if (weight > 0.001 && acc_norm > 0) {
    const sim::Vec3 error = (acc / acc_norm).cross(worldUpInBody(q_));
    if (g.ki > 0 && gyro.squaredNorm() < kSpinLimitRadps * kSpinLimitRadps) {
      drift_ += g.ki * weight * dt * error;
    }
    w += g.kp * weight * error;
  }
  // INAV bounds the learnt drift on every update, whether the acc was used or not
  for (Eigen::Index a = 0; a < 3; ++a) {
    drift_[a] = std::clamp(drift_[a], -g.drift_limit_radps, g.drift_limit_radps);
  }
  w += drift_;
  // INAV integrates the exact rotation; at 500 Hz the first order differs by far less than the
  // float INAV computes in
  integrateBodyRate(q_, w, dt);
}

}  // namespace hil
