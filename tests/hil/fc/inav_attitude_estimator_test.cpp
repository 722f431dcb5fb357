#include <gtest/gtest.h>

#include <cmath>

#include "neatpilot/hil/fc/attitude_estimator.hpp"
#include "neatpilot/hil/fc/flight_core.hpp"
#include "neatpilot/hil/fc/inav_attitude_estimator.hpp"
#include "neatpilot/sim/units.hpp"

namespace {

using hil::InavAttitudeEstimator;
using hil::InavEstimatorGains;
using sim::kDegToRad;
using sim::kRadToDeg;
using sim::Vec3;

const Vec3 kLevelAcc{0, 0, sim::kStandardGravity};
constexpr double kDt = 0.002;  // the attitude rate, 500 Hz

double tiltDeg(const sim::Quat& q) {
  return std::acos(std::clamp((q * Vec3::UnitZ()).z(), -1.0, 1.0)) * kRadToDeg;
}

sim::Quat rolled(double deg) {
  return sim::Quat(Eigen::AngleAxisd(deg * kDegToRad, Vec3::UnitX()));
}

// degrees the estimate moves toward level in one update from 5 degrees of roll
double oneUpdatePullDeg(const Vec3& acc, bool armed, bool fast, const Vec3& gyro = Vec3::Zero()) {
  InavAttitudeEstimator e;
  e.reset(rolled(5));
  e.update(gyro, acc, InavEstimatorGains{}, armed, fast, kDt);
  return 5.0 - tiltDeg(e.attitude());
}

TEST(InavEstimator, LearnsAGyroBiasThatBetaflightsEstimateLeavesAsATilt) {
  // the gyro reads 0.3 deg/s of roll at rest: Betaflight's Mahony holds a tilt of bias / kp,
  // INAV's integral learns the bias and brings the estimate back to level
  const Vec3 bias(0.3 * kDegToRad, 0, 0);
  InavAttitudeEstimator inav;
  hil::AttitudeEstimator betaflight;
  for (int i = 0; i < static_cast<int>(400 / kDt); ++i) {
    inav.update(bias, kLevelAcc, InavEstimatorGains{}, true, false, kDt);
    betaflight.update(bias, kLevelAcc, 0.2, kDt);
  }
  EXPECT_NEAR(tiltDeg(betaflight.attitude()), bias.x() / 0.2 * kRadToDeg, 0.01);  // 1.5 deg
  EXPECT_LT(tiltDeg(inav.attitude()), 0.02);
  EXPECT_NEAR(inav.driftEstimate().x(), -bias.x(), 0.02 * bias.x());
}

TEST(InavEstimator, BoundsTheLearntDrift) {
  // a 1 deg/s bias is beyond INAV's bound, 2 deg/s times the mean kp (0.2): 0.4 deg/s
  InavAttitudeEstimator e;
  for (int i = 0; i < static_cast<int>(200 / kDt); ++i) {
    e.update(Vec3(kDegToRad, 0, 0), kLevelAcc, InavEstimatorGains{}, true, false, kDt);
  }
  EXPECT_DOUBLE_EQ(e.driftEstimate().x(), -InavEstimatorGains{}.drift_limit_radps);
  EXPECT_NEAR(InavEstimatorGains{}.drift_limit_radps * kRadToDeg, 0.4, 0.001);
}

TEST(InavEstimator, TrustsTheAccelerometerLessAwayFromOneG) {
  const double at_1g = oneUpdatePullDeg(kLevelAcc, true, false);
  EXPECT_GT(at_1g, 0);
  // a Gaussian of |acc| / g - 1 with width 0.2: at 1.2 g exp(-1/2)
  EXPECT_NEAR(oneUpdatePullDeg(1.2 * kLevelAcc, true, false) / at_1g, std::exp(-0.5), 0.01);
  EXPECT_NEAR(oneUpdatePullDeg(0.6 * kLevelAcc, true, false) / at_1g, std::exp(-2.0), 0.01);
}

TEST(InavEstimator, PullsTenTimesHarderWhileFastGainsHold) {
  EXPECT_NEAR(oneUpdatePullDeg(kLevelAcc, false, true) / oneUpdatePullDeg(kLevelAcc, false, false),
              10.0, 0.1);
}

TEST(InavEstimator, ArmedItIgnoresTheAccelerometerWhileTurningFast) {
  // yawing at 25 deg/s (beyond 15 + 5) leaves the tilt to the gyro once the rate's 3 Hz
  // low-pass has risen; at 15 deg/s, the slope's middle, half the pull is left
  auto tiltAfterYawing = [](double yaw_dps, bool armed) {
    InavAttitudeEstimator e;
    e.reset(rolled(5));
    for (int i = 0; i < static_cast<int>(2.0 / kDt); ++i) {
      e.update(Vec3(0, 0, yaw_dps * kDegToRad), kLevelAcc, InavEstimatorGains{}, armed, false, kDt);
    }
    return tiltDeg(e.attitude());
  };
  const double muted = tiltAfterYawing(25, true);
  EXPECT_GT(muted, 4.9);  // the first few updates, before the low-pass rose, pulled a little
  // disarmed the rule is off: kp 0.2 for 2 s leaves e^-0.4 of the tilt
  EXPECT_NEAR(tiltAfterYawing(25, false), 5 * std::exp(-0.4), 0.05);
  const double half = tiltAfterYawing(15, true);
  EXPECT_LT(half, muted);
  EXPECT_GT(half, tiltAfterYawing(5, true));
}

TEST(InavEstimator, FlightCoreUsesItForTheInavModelOnly) {
  // a roll gyro bias at rest for 300 s, disarmed after the fast-gain window: the INAV model's
  // estimate learns it, the Betaflight model's holds bias / kp of tilt
  auto tiltAfterBias = [](hil::FcModel model, bool inav_estimator) {
    hil::VirtualFcConfig c;
    c.model = model;
    c.inav_estimator = inav_estimator;
    const auto rt = hil::compileFcConfig(c);
    hil::FlightCore core(rt);
    core.setSensors(Vec3(0.3 * kDegToRad, 0, 0), kLevelAcc);
    double t = 0;
    for (int i = 0; i < static_cast<int>(300 / rt.dt_s); ++i) core.update(t += rt.dt_s);
    return tiltDeg(core.attitude());
  };
  const double betaflight = tiltAfterBias(hil::FcModel::Betaflight, true);
  EXPECT_NEAR(betaflight, 0.3 / 2.5, 0.01);  // bias over Betaflight's disarmed gain
  EXPECT_LT(tiltAfterBias(hil::FcModel::Inav, true), 0.1 * betaflight);
  EXPECT_DOUBLE_EQ(tiltAfterBias(hil::FcModel::Inav, false), betaflight);
}

}  // namespace
