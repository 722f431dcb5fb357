// INAV 9's attitude estimate for fc.model = inav (its imu.c without magnetometer or GPS, as in
// HITL without either): a Mahony filter like Betaflight's, but the accelerometer's pull weighs
// less as |acc| leaves 1 g and, armed, as the rotation rate (through a 3 Hz PT1) passes
// acc_ignore_rate; an integral of the error learns the gyro's drift; and for the first 20 s
// after boot, disarmed, the gains are ten times as high.
#pragma once

#include "neatpilot/sim/frames.hpp"
#include "neatpilot/sim/units.hpp"

namespace hil {

struct InavEstimatorGains {
  double kp = 0.2;                  // ahrs_dcm_kp 2000 / 10000
  double ki = 0.005;                // ahrs_dcm_ki 50 / 10000
  double acc_ignore_rate_dps = 15;  // ahrs_acc_ignore_rate (0: the rate never mutes the acc)
  double acc_ignore_slope_dps = 5;  // ahrs_acc_ignore_slope (0: a hard threshold)
  // 2 deg/s times the mean of the acc's and the compass's kp (0.2 each)
  double drift_limit_radps = 2.0 * sim::kDegToRad * 0.2;
};

class InavAttitudeEstimator {
 public:
  void reset(const sim::Quat& q = sim::Quat::Identity());
  /// One update from the filtered gyro (rad/s) and the accelerometer (m/s^2), body FLU.
  /// `fast_gains`: disarmed in the first 20 s after boot.
  void update(const sim::Vec3& gyro_radps, const sim::Vec3& acc_mps2,
              const InavEstimatorGains& gains, bool armed, bool fast_gains, double dt_s);
  const sim::Quat& attitude() const { return q_; }
  /// The gyro drift learnt so far (rad/s, added to the gyro).
  const sim::Vec3& driftEstimate() const { return drift_; }

 private:
  sim::Quat q_ = sim::Quat::Identity();
  sim::Vec3 drift_{0, 0, 0};
  sim::Vec3 rate_lowpass_{0, 0, 0};  // what the rate-ignore rule reads
};

}  // namespace hil
