// A second-order Butterworth low-pass (bilinear transform, Q = 1/sqrt(2)) on three axes: what
// INAV's acc_lpf_type = BIQUAD applies to its accelerometer, and skips for HITL data.
#pragma once

#include "neatpilot/sim/frames.hpp"

namespace hil {

class BiquadLowpass3 {
 public:
  /// cutoff_hz <= 0 passes the signal through.
  BiquadLowpass3(double cutoff_hz, double sample_rate_hz);
  /// The first sample sets the filter's state, as if it had been there forever.
  sim::Vec3 apply(const sim::Vec3& x);
  void reset() { primed_ = false; }

 private:
  bool pass_ = false, primed_ = false;
  double b0_ = 1, b1_ = 0, b2_ = 0, a1_ = 0, a2_ = 0;
  sim::Vec3 x1_, x2_, y1_, y2_;
};

}  // namespace hil
