#include "neatpilot/hil/fc/attitude_estimator.hpp"

namespace hil {

void integrateBodyRate(sim::Quat& q, const sim::Vec3& w, double dt) {
  const sim::Vec3 h = 0.5 * dt * w;
  const sim::Vec3 dv = q.w() * h + q.vec().cross(h);
  q.w() -= q.vec().dot(h);
  q.vec() += dv;
  q.normalize();
}

void AttitudeEstimator::update(const sim::Vec3& gyro, const sim::Vec3& acc, double kp, double dt) {
  sim::Vec3 w = gyro;
  const double g = acc.norm();
  if (g > 0.1 * sim::kStandardGravity && g < 1.9 * sim::kStandardGravity) {
    // the accelerometer measures "up" in body axes; the estimate predicts it from q
    const sim::Vec3 measured_up = acc * (1.0 / g);
    // world up in the body: the rotation matrix's third row
    const double qw = q_.w(), qx = q_.x(), qy = q_.y(), qz = q_.z();
    const sim::Vec3 predicted_up(2.0 * (qx * qz - qw * qy), 2.0 * (qy * qz + qw * qx),
                                 1.0 - 2.0 * (qx * qx + qy * qy));
    w += kp * measured_up.cross(predicted_up);
  }
  integrateBodyRate(q_, w, dt);
}

}  // namespace hil
