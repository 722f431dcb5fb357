// Attitude estimator of the virtual FC: a Mahony complementary filter on gyro and accelerometer
// (body FLU, SI), like Betaflight's imu.c without the magnetometer.
#pragma once

#include "neatpilot/sim/frames.hpp"

namespace hil {

/// One step of q' = q (0, w) / 2 for a body rate w over dt, first order, then normalised, as
/// Betaflight's imu.c: at the attitude rate the rotation per update is milliradians, far inside
/// its accuracy.
void integrateBodyRate(sim::Quat& q, const sim::Vec3& w_radps, double dt_s);
/// World up in body axes for attitude q: the rotation matrix's third row.
sim::Vec3 worldUpInBody(const sim::Quat& q);

class AttitudeEstimator {
 public:
  void reset(const sim::Quat& q = sim::Quat::Identity()) { q_ = q; }
  /// Integrates the gyro and pulls toward the measured gravity direction with gain kp
  /// (the accelerometer is trusted only within 0.1 g .. 1.9 g).
  void update(const sim::Vec3& gyro_radps, const sim::Vec3& acc_mps2, double kp, double dt_s);
  const sim::Quat& attitude() const { return q_; }

 private:
  sim::Quat q_ = sim::Quat::Identity();
};

}  // namespace hil
