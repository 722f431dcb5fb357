// An IMU read slower than it samples. The accelerometer's reading is the mean of its samples
// since the last read, as a sensor's decimation filter delivers it: its noise then follows the
// noise density at the read rate (sigma / sqrt(n) for n samples) instead of the full-rate sigma,
// which firmware calibrations judge by (INAV's gravity calibration never ends on the full-rate
// spread at 100 Hz). The gyro's reading stays the latest sample: the FC's rate loop runs on it,
// and a mean over 10 ms delays it by 5 ms (seen: INAV at 100 Hz tilting 15 degrees instead of 5).
#pragma once

#include "neatpilot/sim/sensors/imu_model.hpp"

namespace sim {

class ImuAverage {
 public:
  /// Counts a sample once: a sample held over several physics steps (an IMU slower than the
  /// physics) has one time stamp.
  void add(const ImuSample& s) {
    if (count_ > 0 && s.time_s == last_time_s_) return;
    acc_sum_ += s.specific_force_mps2;
    last_time_s_ = s.time_s;
    ++count_;
  }

  /// `latest` with its specific force replaced by the mean since the last take, and starts
  /// over; `latest` as it is when nothing was added since.
  ImuSample take(const ImuSample& latest) {
    if (count_ == 0) return latest;
    ImuSample read = latest;
    read.specific_force_mps2 = acc_sum_ / count_;
    acc_sum_.setZero();
    count_ = 0;
    return read;
  }

 private:
  Vec3 acc_sum_{0, 0, 0};
  double last_time_s_ = 0;
  int count_ = 0;
};

}  // namespace sim
