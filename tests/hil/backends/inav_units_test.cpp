#include <gtest/gtest.h>

#include <cmath>

#include "neatpilot/hil/backends/inav_units.hpp"
#include "neatpilot/sim/frames.hpp"
#include "neatpilot/sim/units.hpp"

namespace {

using sim::Quat;
using sim::Vec3;

TEST(InavUnits, LevelReadsPlus1000MilliG) {
  const auto acc = hil::inavAccMilliG(sim::specificForceBody(Quat::Identity(), Vec3::Zero()));
  EXPECT_EQ(acc, (std::array<std::int16_t, 3>{0, 0, 1000}));
}

TEST(InavUnits, GyroSignsMatchInavsAxes) {
  // a right roll is +x; pitching the nose up is -y in FLU; a clockwise yaw is -z
  EXPECT_EQ(hil::inavGyroDpsX16(Vec3(1, 0, 0))[0], 917);  // 57.2958 deg/s * 16
  EXPECT_LT(hil::inavGyroDpsX16(Vec3(0, -0.5, 0))[1], 0);
  EXPECT_EQ(hil::inavGyroDpsX16(Vec3(0, 0, -sim::kPi))[2], -2880);
}

TEST(InavUnits, Saturates) {
  EXPECT_EQ(hil::saturateI16(1e9), 32767);
  EXPECT_EQ(hil::saturateI16(-1e9), -32768);
  EXPECT_EQ(hil::inavGyroDpsX16(Vec3(100, 0, 0))[0], 32767);  // 5730 deg/s is off the scale
}

TEST(InavUnits, AttitudeConventions) {
  // facing north, right side 10 degrees down, nose 5 degrees down
  const Quat q = sim::quatFromEuler({10 * sim::kPi / 180, 5 * sim::kPi / 180, sim::kPi / 2});
  const auto att = hil::inavAttitudeDecideg(q);
  EXPECT_EQ(att[0], 100);
  EXPECT_EQ(att[1], 50);
  EXPECT_EQ(att[2], 0);
  // facing east is heading 90 degrees
  EXPECT_EQ(hil::inavAttitudeDecideg(Quat::Identity())[2], 900);
}

TEST(InavUnits, IsaPressure) {
  EXPECT_EQ(hil::isaPressurePa(0), 101325u);
  EXPECT_NEAR(static_cast<double>(hil::isaPressurePa(1000)), 89875.0, 5.0);
  // the tracker follows a climb and a descent within rounding of the exact curve
  hil::IsaPressureTracker tracker;
  for (int i = 0; i <= 20000; ++i) {
    const double h = i <= 10000 ? i * 1e-3 : 20.0 - i * 1e-3;
    const auto exact = static_cast<double>(hil::isaPressurePa(h));
    ASSERT_NEAR(static_cast<double>(tracker.pressurePa(h)), exact, 1.0) << h;
  }
  EXPECT_EQ(tracker.pressurePa(-50), hil::isaPressurePa(-50));  // a jump re-anchors
}

}  // namespace

TEST(InavUnits, GpsFieldsRoundTripWithinACentimetre) {
  msp::SimulatorRequest req;
  const sim::Vec3 p(12.34, -56.78, 9.87), v(1.5, -0.25, -0.5);  // east, north, up
  hil::inavGpsFields(p, v, req);
  EXPECT_EQ(req.gps_fix_type, 2);
  EXPECT_TRUE(req.flags & msp::sim_flag::kHasNewGpsData);
  EXPECT_EQ(req.gps_alt_cm, 987);
  EXPECT_LT(req.gps_lat_e7, 0);  // south of home
  EXPECT_GT(req.gps_lon_e7, 0);  // east of home
  // NED velocity: north -25 cm/s, east 150, down 50
  EXPECT_EQ(req.gps_vel_ned_cmps[0], -25);
  EXPECT_EQ(req.gps_vel_ned_cmps[1], 150);
  EXPECT_EQ(req.gps_vel_ned_cmps[2], 50);
  EXPECT_EQ(req.gps_ground_speed_cmps, 152);
  EXPECT_NEAR(req.gps_ground_course_decideg, 995, 1);  // east-south-east, clockwise from north
  EXPECT_LT((hil::enuFromInavGps(req) - p).norm(), 0.01);
  EXPECT_LT((hil::enuVelocityFromInavGps(req) - v).norm(), 0.01);
}

TEST(InavUnits, TheMagnetometerTurnsWithTheQuad) {
  // heading east (the start pose): north lies to the left, +y in FLU
  auto m = hil::inavMagBody(sim::Quat::Identity());
  EXPECT_EQ(m[0], 0);
  EXPECT_EQ(m[1], 16000);
  EXPECT_EQ(m[2], 0);
  // turned 90 degrees left (nose north): north ahead
  m = hil::inavMagBody(sim::quatFromEuler({0, 0, sim::kPi / 2}));
  EXPECT_NEAR(m[0], 16000, 1);
  EXPECT_NEAR(m[1], 0, 1);
  // rolled right 30 degrees while heading east: the field gains a body z part
  m = hil::inavMagBody(sim::quatFromEuler({sim::kPi / 6, 0, 0}));
  EXPECT_NEAR(m[1], 16000 * std::cos(sim::kPi / 6), 1);
  EXPECT_NEAR(std::abs(m[2]), 8000, 1);
}
