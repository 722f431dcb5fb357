#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "neatpilot/hil/fc/flight_core.hpp"
#include "neatpilot/sim/units.hpp"

namespace {

using hil::FlightCore;
namespace block = hil::arming_block;

// AETR: roll, pitch, throttle, yaw, AUX1..4
std::array<std::uint16_t, 8> sticks(std::uint16_t throttle, std::uint16_t aux1,
                                    std::uint16_t roll = 1500) {
  return {roll, 1500, throttle, 1500, aux1, 1000, 1000, 1000};
}

class Core : public ::testing::Test {
 protected:
  hil::VirtualFcRuntime rt = hil::compileFcConfig({});
  FlightCore core{rt};
  double t = 0;

  // runs the loop for `seconds`, sending RC at 50 Hz as a pilot would
  void run(double seconds, const std::array<std::uint16_t, 8>& rc, bool send_rc = true) {
    const int loops = static_cast<int>(std::lround(seconds / rt.dt_s));
    for (int i = 0; i < loops; ++i) {
      t += rt.dt_s;
      if (send_rc && i % 20 == 0) core.receiveRc(rc, t);
      core.update(t);
    }
  }
  void armNormally() {
    run(1.0, sticks(1000, 1000));
    ASSERT_EQ(core.armingDisableFlags(), 0u);
    run(0.05, sticks(1000, 1800));
    ASSERT_TRUE(core.armed());
  }
};

TEST_F(Core, BootBlocksArmingUntilCalibratedWithValidRc) {
  EXPECT_TRUE(core.armingDisableFlags() & block::kCalibrating);
  run(0.1, sticks(1000, 1000));
  EXPECT_TRUE(core.armingDisableFlags() & block::kCalibrating);
  EXPECT_TRUE(core.armingDisableFlags() & block::kRxFailsafe);  // valid RC not yet 0.5 s long
  run(0.6, sticks(1000, 1000));
  EXPECT_EQ(core.armingDisableFlags(), 0u);
  EXPECT_FALSE(core.armed());
}

TEST_F(Core, ArmsOnAux1WithThrottleLowAndDisarmsWhenLowered) {
  armNormally();
  run(0.1, sticks(1000, 1800));
  for (double m : core.motors()) EXPECT_DOUBLE_EQ(m, rt.config.motor_idle);  // armed at idle
  run(0.05, sticks(1000, 1000));
  EXPECT_FALSE(core.armed());
  for (double m : core.motors()) EXPECT_DOUBLE_EQ(m, 0.0);
}

TEST_F(Core, ThrottleUpBlocksArmingAndTheSwitchMustBeCycled) {
  run(1.0, sticks(1300, 1000));
  EXPECT_TRUE(core.armingDisableFlags() & block::kThrottle);
  run(0.1, sticks(1300, 1800));  // raised while blocked
  EXPECT_FALSE(core.armed());
  EXPECT_TRUE(core.armingDisableFlags() & block::kArmSwitch);
  run(0.1, sticks(1000, 1800));  // throttle down, switch still high: latched
  EXPECT_FALSE(core.armed());
  run(0.1, sticks(1000, 1000));  // cycle
  EXPECT_EQ(core.armingDisableFlags(), 0u);
  run(0.1, sticks(1000, 1800));
  EXPECT_TRUE(core.armed());
}

TEST_F(Core, TiltBeyondSmallAngleBlocksArming) {
  // the accelerometer says the quad lies at 40 degrees
  const double a = 40 * sim::kDegToRad;
  core.setSensors(sim::Vec3::Zero(), sim::Vec3(0, std::sin(a), std::cos(a)) * 9.80665);
  run(1.5, sticks(1000, 1000));
  EXPECT_TRUE(core.armingDisableFlags() & block::kAngle);
  run(0.1, sticks(1000, 1800));
  EXPECT_FALSE(core.armed());
}

TEST_F(Core, NoOrInvalidRcBlocksArming) {
  run(1.0, sticks(1000, 1000), false);
  EXPECT_TRUE(core.armingDisableFlags() & block::kRxFailsafe);
  EXPECT_TRUE(core.rxLost());
  // five channels only: AUX2..4 read 0, but the flight channels are valid
  std::array<std::uint16_t, 4> four{1500, 1500, 1000, 1500};  // no AUX1 either
  for (int i = 0; i < 1000; ++i) {
    t += rt.dt_s;
    if (i % 20 == 0) core.receiveRc(four, t);
    core.update(t);
  }
  EXPECT_FALSE(core.rxLost());
  EXPECT_FALSE(core.armed());  // AUX1 missing: no arm switch at all
}

TEST_F(Core, RcLossFailsSafeThenDisarms) {
  armNormally();
  run(0.5, sticks(1500, 1800, 1700));
  EXPECT_GT(core.motors()[0], rt.config.motor_idle);
  // the link drops: within 150 ms RX is lost and the sticks go to their failsafe values
  run(0.2, sticks(1500, 1800), false);
  EXPECT_TRUE(core.rxLost());
  EXPECT_TRUE(core.armed());  // stage 1
  EXPECT_DOUBLE_EQ(core.channels()[hil::kThrottle], rt.config.rx_min_us);
  EXPECT_DOUBLE_EQ(core.channels()[hil::kRoll], 1500);
  // after the failsafe delay: stage 2 drops (disarms)
  run(1.5, sticks(1500, 1800), false);
  EXPECT_FALSE(core.armed());
  EXPECT_TRUE(core.failsafeActive());
  EXPECT_TRUE(core.armingDisableFlags() & block::kFailsafe);
  for (double m : core.motors()) EXPECT_DOUBLE_EQ(m, 0.0);
  // the link returns with AUX1 still high: no re-arm until the switch is cycled
  run(1.0, sticks(1000, 1800));
  EXPECT_FALSE(core.armed());
  EXPECT_TRUE(core.armingDisableFlags() & block::kArmSwitch);
  run(0.1, sticks(1000, 1000));
  run(0.1, sticks(1000, 1800));
  EXPECT_TRUE(core.armed());
}

TEST_F(Core, OutOfRangeChannelIsHeldThenReplaced) {
  armNormally();
  run(0.2, sticks(1400, 1800, 1600));
  auto bad = sticks(1400, 1800, 3000);  // roll out of range
  run(0.2, bad);
  EXPECT_DOUBLE_EQ(core.channels()[hil::kRoll], 1600);  // held
  run(0.2, bad);
  EXPECT_DOUBLE_EQ(core.channels()[hil::kRoll], 1500);  // then centred
  EXPECT_TRUE(core.rxLost());
}

TEST_F(Core, AngleModeRollStickCommandsARightRoll) {
  armNormally();
  // a level, still quad with centred sticks asks for nothing
  run(0.5, sticks(1500, 1800));
  EXPECT_NEAR(core.mixerInput().roll, 0.0, 1e-9);
  EXPECT_NEAR(core.mixerInput().pitch, 0.0, 1e-9);
  run(0.1, sticks(1500, 1800, 1800));
  EXPECT_GT(core.mixerInput().roll, 0.0);
  EXPECT_NEAR(core.mixerInput().pitch, 0.0, 1e-9);
}

TEST_F(Core, RatePidOpposesUnwantedRotation) {
  hil::VirtualFcConfig acro;
  acro.mode = hil::FlightMode::Acro;
  rt = hil::compileFcConfig(acro);
  FlightCore c(rt);
  for (int i = 0; i < 1000; ++i) {
    t += rt.dt_s;
    if (i % 20 == 0) c.receiveRc(sticks(1000, i < 900 ? 1000 : 1800), t);
    c.update(t);
  }
  ASSERT_TRUE(c.armed());
  c.setSensors(sim::Vec3(0.5, -0.5, 0.5), sim::Vec3(0, 0, 9.80665));
  for (int i = 0; i < 5; ++i) {
    t += rt.dt_s;
    c.update(t);
  }
  EXPECT_LT(c.mixerInput().roll, 0);   // rolling right: push left
  EXPECT_GT(c.mixerInput().pitch, 0);  // nose going up: push nose down
  EXPECT_LT(c.mixerInput().yaw, 0);    // yawing left: push right
  // P alone: Kp = 0.032029 * 45 per deg/s
  EXPECT_NEAR(rt.pid[0].kp, 0.032029 * 45, 1e-12);
}

TEST_F(Core, AngleModeRateOutputGoesThroughThePt3) {
  // the same roll stick step with and without the level filter: without it the step's first
  // loop already moves the setpoint, and the feedforward kicks; through the PT3 it barely moves
  hil::VirtualFcConfig unfiltered_config;
  unfiltered_config.level_lpf_hz = 0;
  const auto unfiltered_rt = hil::compileFcConfig(unfiltered_config);
  FlightCore unfiltered(unfiltered_rt);
  double roll[2] = {0, 0};
  FlightCore* cores[2] = {&core, &unfiltered};
  for (int c = 0; c < 2; ++c) {
    double now = 0;
    auto run_core = [&](int loops, const std::array<std::uint16_t, 8>& rc) {
      for (int i = 0; i < loops; ++i) {
        now += rt.dt_s;
        if (i % 20 == 0) cores[c]->receiveRc(rc, now);
        cores[c]->update(now);
      }
    };
    run_core(1000, sticks(1000, 1000));
    run_core(50, sticks(1000, 1800));
    ASSERT_TRUE(cores[c]->armed());
    run_core(500, sticks(1500, 1800));
    run_core(1, sticks(1500, 1800, 1800));  // the loop that sees the step
    roll[c] = cores[c]->mixerInput().roll;
  }
  EXPECT_GT(roll[0], 0.0);
  EXPECT_LT(roll[0], 0.1 * roll[1]);
}

TEST(CoreAttitude, UpdatesAtItsOwnRateFromTheMeanGyroAfterTheGyrosLowPasses) {
  // the gyro alternates 2 and 0 rad/s about z: the estimate must integrate the mean, 1 rad/s,
  // not whichever sample falls on the update
  auto yawAfterOneSecond = [](const hil::VirtualFcConfig& c, std::uint64_t* updates) {
    const auto rt = hil::compileFcConfig(c);
    FlightCore core(rt);
    double t = 0;
    for (int i = 0; i < 1000; ++i) {
      t += rt.dt_s;
      core.setSensors(sim::Vec3(0, 0, i % 2 == 0 ? 2.0 : 0.0), sim::Vec3(0, 0, 9.80665));
      core.update(t);
    }
    *updates = core.attitudeUpdates();
    return sim::eulerFromQuat(core.attitude()).yaw_rad;
  };
  hil::VirtualFcConfig unfiltered;
  unfiltered.gyro_lpf_hz = 0;
  unfiltered.gyro_lpf2_hz = 0;
  std::uint64_t updates = 0;
  EXPECT_NEAR(yawAfterOneSecond(unfiltered, &updates), 1.0, 1e-6);
  EXPECT_EQ(updates, 500u);  // 500 Hz at a 1 kHz loop
  // Betaflight's gyro low-passes (250 and 500 Hz PT1s) delay the rate by under a millisecond:
  // the estimate then lags that much of the turn, and no more
  const double filtered = yawAfterOneSecond({}, &updates);
  EXPECT_LT(filtered, 1.0 - 1e-4);
  EXPECT_GT(filtered, 1.0 - 1.5e-3);
}

TEST(Estimator, ConvergesToTheMeasuredTiltAndIntegratesTheGyro) {
  hil::AttitudeEstimator est;
  const double a = 0.3;
  for (int i = 0; i < 5000; ++i)
    est.update(sim::Vec3::Zero(), sim::Vec3(0, std::sin(a), std::cos(a)) * 9.8, 2.5, 0.001);
  EXPECT_NEAR(sim::eulerFromQuat(est.attitude()).roll_rad, a, 1e-3);
  hil::AttitudeEstimator spin;
  for (int i = 0; i < 1000; ++i)
    spin.update(sim::Vec3(0, 0, 1.0), sim::Vec3(0, 0, 9.8), 0.25, 0.001);
  EXPECT_NEAR(sim::eulerFromQuat(spin.attitude()).yaw_rad, 1.0, 1e-6);
}

}  // namespace
