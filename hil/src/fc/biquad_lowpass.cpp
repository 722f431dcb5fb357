#include "neatpilot/hil/fc/biquad_lowpass.hpp"

#include <cmath>

#include "neatpilot/sim/frames.hpp"

namespace hil {

BiquadCoefficients biquadLowpass(double cutoff_hz, double sample_rate_hz) {
  if (cutoff_hz <= 0 || cutoff_hz >= sample_rate_hz / 2) return {};
  const double omega = 2.0 * sim::kPi * cutoff_hz / sample_rate_hz;
  const double sn = std::sin(omega), cs = std::cos(omega);
  const double alpha = sn / (2.0 * (1.0 / std::sqrt(2.0)));
  const double a0 = 1.0 + alpha;
  BiquadCoefficients k;
  k.b0 = (1.0 - cs) / 2.0 / a0;
  k.b1 = (1.0 - cs) / a0;
  k.b2 = k.b0;
  k.a1 = -2.0 * cs / a0;
  k.a2 = (1.0 - alpha) / a0;
  return k;
}

BiquadLowpass3::BiquadLowpass3(double cutoff_hz, double sample_rate_hz)
    : pass_(cutoff_hz <= 0 || cutoff_hz >= sample_rate_hz / 2),
      k_(biquadLowpass(cutoff_hz, sample_rate_hz)) {}

sim::Vec3 BiquadLowpass3::apply(const sim::Vec3& x) {
  if (pass_) return x;
  if (!primed_) {
    x1_ = x2_ = y1_ = y2_ = x;
    primed_ = true;
  }
  const sim::Vec3 y = k_.b0 * x + k_.b1 * x1_ + k_.b2 * x2_ - k_.a1 * y1_ - k_.a2 * y2_;
  x2_ = x1_;
  x1_ = x;
  y2_ = y1_;
  y1_ = y;
  return y;
}

}  // namespace hil
