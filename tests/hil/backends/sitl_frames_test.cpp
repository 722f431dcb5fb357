// The one conversion from neatpilot's frames to Betaflight SITL's fdm packet: master's Gazebo
// bridge, and the release line's (2025.12) older reading of the same packet.
#include <gtest/gtest.h>

#include <cmath>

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

// Betaflight 2025.12's SITL negates the yaw rate it reads and mirrors pitch and yaw in the
// rotation matrix it builds from the quaternion; master reads the gyro as (x, -y, z) and rebuilds
// a proper attitude (undo the Rx(180) conjugation, then ENU into NWU), as their sitl.c and imu.c
// write out. Both must end with the same gyro and the same world-up row, from which angle mode
// takes roll and pitch.
TEST(SitlFrames, MasterAndTheReleaseLineEndWithTheSameGyroTiltAndMotors) {
  sim::ImuSample imu;
  imu.gyro_radps = {0.1, 0.2, 0.3};
  imu.specific_force_mps2 = {0.5, -0.25, 9.80665};
  const sim::Quat q = sim::quatFromEuler({0.1, -0.2, 0.7});
  const auto master = hil::toSitlFrames(imu, q, hil::SitlFrames::Gazebo);
  const auto release = hil::toSitlFrames(imu, q, hil::SitlFrames::Release2025);
  // what each sitl.c makes of its packet's gyro: (x, -y, z) on master, (x, -y, -z) on 2025.12
  const std::array<double, 3> master_reads{master.gyro[0], -master.gyro[1], master.gyro[2]};
  const std::array<double, 3> release_reads{release.gyro[0], -release.gyro[1], -release.gyro[2]};
  EXPECT_EQ(master_reads, (std::array<double, 3>{0.1, 0.2, 0.3}));
  EXPECT_EQ(release_reads, master_reads);
  EXPECT_EQ(master.acc, release.acc);
  // master's attitude: its sitl.c's reconstruction, written out
  const double k = std::sqrt(0.5);
  const double w = master.quat[0], x = master.quat[1], y = -master.quat[2], z = -master.quat[3];
  const sim::Quat master_att(k * (w - z), k * (x - y), k * (y + x), k * (z + w));
  // 2025.12's: the packet's quaternion as a matrix, with [1][0] and [2][0] negated (imu.c)
  Eigen::Matrix3d release_att =
      sim::Quat(release.quat[0], release.quat[1], release.quat[2], release.quat[3])
          .toRotationMatrix();
  release_att(1, 0) = -release_att(1, 0);
  release_att(2, 0) = -release_att(2, 0);
  const Eigen::RowVector3d up = q.toRotationMatrix().row(2);
  EXPECT_TRUE(master_att.toRotationMatrix().row(2).isApprox(up, 1e-12));
  EXPECT_TRUE(release_att.row(2).isApprox(up, 1e-12));
  // 2025.12's motor packet: motor 2, 3, 4, then 1 (its sitl.c); master's in Betaflight's order
  for (int motor = 0; motor < 4; ++motor) {
    EXPECT_EQ(hil::sitlMotorSlot(hil::SitlFrames::Gazebo, motor), motor);
    EXPECT_EQ(hil::sitlMotorSlot(hil::SitlFrames::Release2025, motor), (motor + 3) % 4);
  }
  // told apart by MSP_FC_VERSION's year
  EXPECT_EQ(hil::sitlFramesOfVersion(25), hil::SitlFrames::Release2025);
  EXPECT_EQ(hil::sitlFramesOfVersion(26), hil::SitlFrames::Gazebo);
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
