#include <gtest/gtest.h>

#include "neatpilot/sim/frames.hpp"

namespace {

using sim::Quat;
using sim::Vec3;

void expectNear(const Vec3& a, const Vec3& b, double tol = 1e-12) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
  EXPECT_NEAR(a.z(), b.z(), tol);
}

TEST(Frames, AccelerometerReadsPlusOneGAtRest) {
  expectNear(sim::specificForceBody(Quat::Identity(), Vec3::Zero()),
             Vec3(0, 0, sim::kStandardGravity));
}

TEST(Frames, FreeFallReadsZero) {
  expectNear(sim::specificForceBody(Quat::Identity(), Vec3(0, 0, -sim::kStandardGravity)),
             Vec3::Zero());
}

TEST(Frames, RollingRightMovesGravityOntoBodyY) {
  // right side down by 90 degrees: the left axis points up, so +g appears on body +y
  const Quat q = sim::quatFromEuler({sim::kPi / 2, 0, 0});
  expectNear(sim::specificForceBody(q, Vec3::Zero()), Vec3(0, sim::kStandardGravity, 0), 1e-9);
}

TEST(Frames, PositivePitchLowersTheNose) {
  const Quat q = sim::quatFromEuler({0, 0.3, 0});
  EXPECT_LT(sim::bodyToWorld(q, Vec3::UnitX()).z(), 0.0);
}

TEST(Frames, EulerRoundTrip) {
  const sim::EulerZyx e{0.2, -0.4, 2.5};
  const auto back = sim::eulerFromQuat(sim::quatFromEuler(e));
  EXPECT_NEAR(back.roll_rad, e.roll_rad, 1e-12);
  EXPECT_NEAR(back.pitch_rad, e.pitch_rad, 1e-12);
  EXPECT_NEAR(back.yaw_rad, e.yaw_rad, 1e-12);
}

TEST(Frames, HeadingIsClockwiseFromNorth) {
  EXPECT_NEAR(sim::headingFromEnuYaw(sim::kPi / 2), 0.0, 1e-12);           // facing north
  EXPECT_NEAR(sim::headingFromEnuYaw(0.0), sim::kPi / 2, 1e-12);           // facing east
  EXPECT_NEAR(sim::headingFromEnuYaw(sim::kPi), 3 * sim::kPi / 2, 1e-12);  // facing west
}

}  // namespace
