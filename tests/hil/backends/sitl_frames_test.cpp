// The one conversion from neatpilot's frames to Betaflight SITL's fdm packet (master, Gazebo
// bridge).
#include <gtest/gtest.h>

#include "neatpilot/hil/backends/betaflight_sitl_backend.hpp"

namespace {

TEST(SitlFrames, GyroFlipsPitchOnlyAndAccIsNegatedSpecificForce) {
  sim::ImuSample imu;
  imu.gyro_radps = {0.1, 0.2, 0.3};  // FLU: roll right, nose down, yaw left
  imu.specific_force_mps2 = {0.5, -0.25, 9.80665};
  const auto f = hil::toSitlFrames(imu, sim::Quat::Identity());
  // SITL's bridge maps (x, -y, z) onto Betaflight's FLU gyro, so FLU goes out as (x, -y, z)
  EXPECT_EQ(f.gyro, (std::array<double, 3>{0.1, -0.2, 0.3}));
  // and Betaflight reads -acc: a level quad must arrive as -g on z
  EXPECT_EQ(f.acc, (std::array<double, 3>{-0.5, 0.25, -9.80665}));
}

TEST(SitlFrames, QuaternionIsConjugatedByRx180) {
  const sim::Quat q = sim::quatFromEuler({0.1, -0.2, 0.7});
  const auto f = hil::toSitlFrames({}, q);
  EXPECT_DOUBLE_EQ(f.quat[0], q.w());
  EXPECT_DOUBLE_EQ(f.quat[1], q.x());
  EXPECT_DOUBLE_EQ(f.quat[2], -q.y());
  EXPECT_DOUBLE_EQ(f.quat[3], -q.z());
  // undoing the conjugation gives the attitude back: what sitl.c does before its ENU->NWU turn
  const sim::Quat back(f.quat[0], f.quat[1], -f.quat[2], -f.quat[3]);
  EXPECT_TRUE(back.isApprox(q, 1e-15));
}

// A pause of neatpilot's own process (a loaded machine) can leave one packet unanswered after a
// long gap, and a live SITL on a loaded machine may leave a second unanswered; neither is a dead
// SITL. Two hundred unanswered packets in a row over 2 s are.
TEST(SitlSilence, AShortSilenceOrAPauseOfOurOwnIsNotALostSitl) {
  using namespace std::chrono_literals;
  EXPECT_FALSE(hil::motorSilenceMeansSitlIsGone(1, 3s));
  EXPECT_FALSE(hil::motorSilenceMeansSitlIsGone(100, 1s));
  EXPECT_FALSE(hil::motorSilenceMeansSitlIsGone(199, 5s));
  EXPECT_FALSE(hil::motorSilenceMeansSitlIsGone(300, 1900ms));
  EXPECT_TRUE(hil::motorSilenceMeansSitlIsGone(200, 2010ms));
  EXPECT_TRUE(hil::motorSilenceMeansSitlIsGone(1000, 10s));
}

// MSP_STATUS's cycle time is the PID task's last period: 0 until that task first ran. A SITL
// just up may not have run it yet; 3 s of set-up later it has, unless its gyro loop is dead.
TEST(SitlGyroLoop, ACycleTimeOfZeroAfterThreeSecondsMeansTheLoopNeverRan) {
  using namespace std::chrono_literals;
  EXPECT_FALSE(hil::gyroLoopNeverRan(0, 500ms));
  EXPECT_FALSE(hil::gyroLoopNeverRan(0, 2900ms));
  EXPECT_TRUE(hil::gyroLoopNeverRan(0, 3100ms));
  EXPECT_FALSE(hil::gyroLoopNeverRan(1000, 3100ms));
  EXPECT_FALSE(hil::gyroLoopNeverRan(125, 60s));
}

}  // namespace
