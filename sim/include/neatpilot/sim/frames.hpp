// Frames and units: world ENU (z up), body FLU (x forward, y left, z up), Hamilton quaternions
// (w, x, y, z) that rotate body vectors into the world. Everything here is SI.
#pragma once

#include <Eigen/Geometry>

#include "neatpilot/sim/units.hpp"

namespace sim {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

inline Vec3 bodyToWorld(const Quat& q_body_to_world, const Vec3& v_body) {
  return q_body_to_world * v_body;
}
inline Vec3 worldToBody(const Quat& q_body_to_world, const Vec3& v_world) {
  return q_body_to_world.conjugate() * v_world;
}

/// What an ideal accelerometer on the body reads: (a - g) in body axes, with g = (0, 0, -9.80665)
/// in ENU, so a quad at rest or hovering reads (0, 0, +g).
Vec3 specificForceBody(const Quat& q_body_to_world, const Vec3& accel_world_mps2);

/// Z-Y-X Tait-Bryan angles of the body in ENU, radians: q = Rz(yaw) * Ry(pitch) * Rx(roll).
/// roll > 0 lowers the right side, pitch > 0 lowers the nose (rotation about +y, the left axis),
/// yaw > 0 turns the nose counter-clockwise seen from above, 0 = facing east.
struct EulerZyx {
  double roll_rad = 0;
  double pitch_rad = 0;
  double yaw_rad = 0;
};

EulerZyx eulerFromQuat(const Quat& q_body_to_world);
Quat quatFromEuler(const EulerZyx& e);

/// Compass heading (clockwise from north, [0, 2 pi)) of the body x axis.
double headingFromEnuYaw(double yaw_rad);

}  // namespace sim
