#include "neatpilot/hil/attitude_estimator.hpp"

namespace hil {

void AttitudeEstimator::update(const sim::Vec3& gyro, const sim::Vec3& acc, double kp, double dt) {
  sim::Vec3 w = gyro;
  const double g = acc.norm();
  if (g > 0.1 * sim::kStandardGravity && g < 1.9 * sim::kStandardGravity) {
    // the accelerometer measures "up" in body axes; the estimate predicts it from q
    const sim::Vec3 measured_up = acc / g;
    const sim::Vec3 predicted_up = q_.conjugate() * sim::Vec3::UnitZ();
    w += kp * measured_up.cross(predicted_up);
  }
  const double angle = w.norm() * dt;
  if (angle > 0) q_ = (q_ * sim::Quat(Eigen::AngleAxisd(angle, w / w.norm()))).normalized();
}

}  // namespace hil
