#include "neatpilot/hil/fc/attitude_estimator.hpp"

namespace hil {

void integrateBodyRate(sim::Quat& q, const sim::Vec3& w, double dt) {
  const sim::Vec3 h = 0.5 * dt * w;
  const sim::Vec3 dv = q.w() * h + q.vec().cross(h);
  q.w() -= q.vec().dot(h);
  q.vec() += dv;
  q.normalize();
}

sim::Vec3 worldUpInBody(const sim::Quat& q) {
  const double qw = q.w(), qx = q.x(), qy = q.y(), qz = q.z();
  return {2.0 * (qx * qz - qw * qy), 2.0 * (qy * qz + qw * qx), 1.0 - 2.0 * (qx * qx + qy * qy)};
}

void AttitudeEstimator::update(const sim::Vec3& gyro, const sim::Vec3& acc, double kp, double dt) {
  sim::Vec3 w = gyro;
  const double g = acc.norm();
  if (g > 0.1 * sim::kStandardGravity && g < 1.9 * sim::kStandardGravity) {
    // the accelerometer measures "up" in body axes; the estimate predicts it from q
    const sim::Vec3 measured_up = acc * (1.0 / g);
    const sim::Vec3 predicted_up = worldUpInBody(q_);
    w += kp * measured_up.cross(predicted_up);
  }
  integrateBodyRate(q_, w, dt);
}

}  // namespace hil
