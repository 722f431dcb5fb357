#include "neatpilot/hil/fc/biquad_lowpass.hpp"

#include <cmath>

#include "neatpilot/sim/frames.hpp"

namespace hil {

BiquadLowpass3::BiquadLowpass3(double cutoff_hz, double sample_rate_hz) {
  if (cutoff_hz <= 0 || cutoff_hz >= sample_rate_hz / 2) {
    pass_ = true;
    return;
  }
  const double omega = 2.0 * sim::kPi * cutoff_hz / sample_rate_hz;
  const double sn = std::sin(omega), cs = std::cos(omega);
  const double alpha = sn / (2.0 * (1.0 / std::sqrt(2.0)));
  const double a0 = 1.0 + alpha;
  b0_ = (1.0 - cs) / 2.0 / a0;
  b1_ = (1.0 - cs) / a0;
  b2_ = b0_;
  a1_ = -2.0 * cs / a0;
  a2_ = (1.0 - alpha) / a0;
}

sim::Vec3 BiquadLowpass3::apply(const sim::Vec3& x) {
  if (pass_) return x;
  if (!primed_) {
    x1_ = x2_ = y1_ = y2_ = x;
    primed_ = true;
  }
  const sim::Vec3 y = b0_ * x + b1_ * x1_ + b2_ * x2_ - a1_ * y1_ - a2_ * y2_;
  x2_ = x1_;
  x1_ = x;
  y2_ = y1_;
  y1_ = y;
  return y;
}

}  // namespace hil
