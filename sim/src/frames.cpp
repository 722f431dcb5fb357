#include "neatpilot/sim/frames.hpp"

#include <algorithm>
#include <cmath>

namespace sim {

Vec3 specificForceBody(const Quat& q_body_to_world, const Vec3& accel_world_mps2) {
  const Vec3 gravity_world(0.0, 0.0, -kStandardGravity);
  return worldToBody(q_body_to_world, accel_world_mps2 - gravity_world);
}

EulerZyx eulerFromQuat(const Quat& q) {
  const Quat n = q.normalized();
  const double w = n.w(), x = n.x(), y = n.y(), z = n.z();
  EulerZyx e;
  e.roll_rad = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double s = std::clamp(2.0 * (w * y - z * x), -1.0, 1.0);
  e.pitch_rad = std::asin(s);
  e.yaw_rad = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return e;
}

Quat quatFromEuler(const EulerZyx& e) {
  return Quat(Eigen::AngleAxisd(e.yaw_rad, Vec3::UnitZ()) *
              Eigen::AngleAxisd(e.pitch_rad, Vec3::UnitY()) *
              Eigen::AngleAxisd(e.roll_rad, Vec3::UnitX()));
}

double headingFromEnuYaw(double yaw_rad) {
  double h = kPi / 2.0 - yaw_rad;
  // a yaw from atan2 is within a turn of the range: add one turn instead of calling fmod
  if (h < 0 && h >= -2.0 * kPi) return h + 2.0 * kPi < 2.0 * kPi ? h + 2.0 * kPi : 0.0;
  if (h >= 0 && h < 2.0 * kPi) return h;
  h = std::fmod(h, 2.0 * kPi);
  if (h < 0) h += 2.0 * kPi;
  return h;
}

}  // namespace sim
