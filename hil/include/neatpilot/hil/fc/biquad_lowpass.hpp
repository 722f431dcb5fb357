// A second-order Butterworth low-pass (bilinear transform, Q = 1/sqrt(2)) on three axes: what
// INAV's acc_lpf_type = BIQUAD applies to its accelerometer, and skips for HITL data.
#pragma once

#include "neatpilot/sim/frames.hpp"

namespace hil {

/// The filter's coefficients, normalised by a0; {1, 0, 0, 0, 0} passes the signal through.
struct BiquadCoefficients {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
};
/// cutoff_hz <= 0 or at Nyquist and above: the pass-through.
BiquadCoefficients biquadLowpass(double cutoff_hz, double sample_rate_hz);

/// One channel's memory (direct form I), from zero.
struct BiquadState {
  double x1 = 0, x2 = 0, y1 = 0, y2 = 0;
};
inline double applyBiquad(const BiquadCoefficients& k, BiquadState& s, double x) {
  const double y = k.b0 * x + k.b1 * s.x1 + k.b2 * s.x2 - k.a1 * s.y1 - k.a2 * s.y2;
  s.x2 = s.x1;
  s.x1 = x;
  s.y2 = s.y1;
  s.y1 = y;
  return y;
}

class BiquadLowpass3 {
 public:
  /// cutoff_hz <= 0 passes the signal through.
  BiquadLowpass3(double cutoff_hz, double sample_rate_hz);
  /// The first sample sets the filter's state, as if it had been there forever.
  sim::Vec3 apply(const sim::Vec3& x);
  void reset() { primed_ = false; }

 private:
  bool pass_ = false, primed_ = false;
  BiquadCoefficients k_;
  sim::Vec3 x1_, x2_, y1_, y2_;
};

}  // namespace hil
