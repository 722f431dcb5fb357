// INAV's rate loop in the virtual FC (fc.model = inav): its gains in INAV's units, the I term's
// bound and unwinding, the control derivative, D-boost and the gyro's Kalman.
#include "neatpilot/hil/fc/inav_rate_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "neatpilot/hil/fc/flight_core.hpp"
#include "neatpilot/hil/fc/flight_math.hpp"

namespace {

using namespace hil;

VirtualFcRuntime inavRuntime(VirtualFcConfig c = {}) {
  c.model = FcModel::Inav;
  return compileFcConfig(c);
}

// n loops of one axis at a constant target and gyro; the last sum
double hold(const VirtualFcRuntime& rt, std::size_t axis, InavRateAxis& s, double target,
            double gyro, int n, double limit = 500, bool integrate = true) {
  double out = 0;
  for (int i = 0; i < n; ++i) out = inavRatePidStep(rt, axis, s, target, gyro, limit, integrate);
  return out;
}

TEST(InavRateLoop, OnlyTheInavModelWithItsRateLoopFliesIt) {
  EXPECT_FALSE(compileFcConfig({}).inav_rate_loop);
  EXPECT_TRUE(inavRuntime().inav_rate_loop);
  VirtualFcConfig off;
  off.inav_rate_loop = false;
  EXPECT_FALSE(inavRuntime(off).inav_rate_loop);
}

// INAV filters gyro.gyroADCf in place each loop, and in HITL only the simulator writes it: a
// sample passes the main PT1 once at the loop's coefficient (60 Hz at 2 kHz, a sample every
// 2 ms: 15 Hz), and the anti-aliasing PT1 (in the gyro driver's read) not at all
TEST(InavRateLoop, InHitlEachGyroSamplePassesTheMainLowPassOnce) {
  const auto hitl = inavRuntime();
  EXPECT_NEAR(hitl.inav_gyro_alpha, pt1Alpha(15.0, hitl.dt_s), 1e-3 * hitl.inav_gyro_alpha);
  EXPECT_DOUBLE_EQ(hitl.inav_gyro_anti_alias_alpha, 1.0);
  VirtualFcConfig own;
  own.inav_hitl_period_ms = 0;  // INAV's own gyro: every loop a new sample
  const auto rt = inavRuntime(own);
  EXPECT_DOUBLE_EQ(rt.inav_gyro_alpha, pt1Alpha(60.0, rt.dt_s));
  EXPECT_DOUBLE_EQ(rt.inav_gyro_anti_alias_alpha, pt1Alpha(250.0, rt.dt_s));
  VirtualFcConfig board;  // a USB board's HITL at 100 Hz: about 3 Hz
  board.inav_hitl_period_ms = 10;
  EXPECT_NEAR(inavRuntime(board).inav_gyro_alpha, pt1Alpha(3.0, rt.dt_s),
              0.02 * pt1Alpha(3.0, rt.dt_s));
}

TEST(InavRateLoop, PAndIFollowInavsScale) {
  VirtualFcConfig c;
  c.inav_pid[2].f = 0;
  const auto rt = inavRuntime(c);
  InavRateAxis s;
  // yaw (no relax, no D; CD off): P 85 / 31 per deg/s at once, I 45 / 4 per deg/s and second
  const double first = inavRatePidStep(rt, 2, s, 10, 0, 400, true);
  EXPECT_NEAR(first, 10 * 85 / 31.0, 1e-9);
  const double after_100ms = hold(rt, 2, s, 10, 0, 99, 400);
  EXPECT_NEAR(after_100ms - first, 10 * 45 / 4.0 * 0.099, 0.02);
}

TEST(InavRateLoop, TheITermIsBoundedToAThirdOfTheSumAndUnwindsWhenClamped) {
  const auto rt = inavRuntime();
  InavRateAxis s;
  hold(rt, 2, s, 20, 0, 20000, 400);  // 20 s of a 20 deg/s error: I would pass 4,000
  EXPECT_NEAR(s.iterm, 0.33 * 400, 1e-9);
  // a sum beyond the limit unwinds I by back-calculation, faster the further beyond
  InavRateAxis a, b;
  hold(rt, 2, a, 0, 0, 1);
  a.iterm = b.iterm = 100;
  hold(rt, 2, a, 300, 300, 1);  // no error, no clamp
  EXPECT_NEAR(a.iterm, 100, 1e-9);
  const double clamped = inavRatePidStep(rt, 2, b, 300, 100, 400, true);
  EXPECT_DOUBLE_EQ(clamped, 400);  // P alone asks 548
  const auto& k = rt.inav_pid[2];
  const double sum = k.kp * 200 + 100 +
                     k.kcd * 300 * 1000 * rt.inav_cd_alpha * rt.inav_cd_alpha * rt.inav_cd_alpha;
  EXPECT_NEAR(b.iterm, 100 + (200 * k.ki + (400 - sum) * k.kt) * rt.dt_s, 1e-6);
  EXPECT_LT(b.iterm, 100);
}

TEST(InavRateLoop, TheControlDerivativeFollowsTheTargetsSpeed) {
  const auto rt = inavRuntime();
  InavRateAxis s;
  // a target ramping at 500 deg/s^2 with the gyro on it, I off: no error, so P is zero, D
  // (yaw's is 0) too, and the sum is CD alone once its PT3 settles, 60 / 7270 per deg/s^2
  double out = 0, target = 0;
  for (int i = 0; i < 500; ++i) {
    target += 0.5;
    out = inavRatePidStep(rt, 2, s, target, target, 400, false);
  }
  EXPECT_NEAR(out, 500 * 60 / 7270.0, 1e-3);
}

TEST(InavRateLoop, DBoostRaisesDOnAShakenGyroAndLowersItOnFastSticks) {
  // D alone (P, I and CD off): the gyro shaken at 20 Hz by 200 deg/s, 25,000 deg/s^2 at its
  // peak, well past the 7,500 of full boost; D's peaks grow by d_boost_max
  auto peak_d = [](double boost_max) {
    VirtualFcConfig c;
    c.inav_pid[0] = {0, 0, 23, 0};
    c.inav_d_boost_max = boost_max;
    const auto rt = inavRuntime(c);
    InavRateAxis s;
    double peak = 0;
    for (int i = 0; i < 3000; ++i) {
      const double g = 200 * std::sin(2 * 3.141592653589793 * 20 * i * rt.dt_s);
      const double d = inavRatePidStep(rt, 0, s, 0, g, 500, false);
      if (i >= 2000) peak = std::max(peak, std::abs(d));
    }
    return peak;
  };
  EXPECT_NEAR(peak_d(1.25) / peak_d(1.0), 1.25, 0.02);
  // the target racing at 10,000 deg/s^2 back and forth, the gyro still: the boost goes to its
  // floor, half of D
  const auto rt = inavRuntime();
  InavRateAxis steered;
  for (int i = 0; i < 3000; ++i) {
    const double t = (i / 100) % 2 == 0 ? (i % 100) * 10.0 : (100 - i % 100) * 10.0;
    inavRatePidStep(rt, 0, steered, t, 0, 500, false);
  }
  EXPECT_LE(steered.d_boost, 0.5);
}

// INAV's Kalman: its measurement noise is the spread of the last 64 samples, so it follows a
// quiet gyro closely and a widely swinging one loosely
TEST(InavRateLoop, TheKalmanSettlesOnASteadyRateAndLagsMoreTheWiderTheRateSwings) {
  const auto rt = inavRuntime();
  InavGyroAxis g;
  double out = 0;
  for (int i = 0; i < 3000; ++i) out = inavGyroFilter(rt, g, 50, 0);
  EXPECT_NEAR(out, 50, 1e-3);
  VirtualFcConfig no_kalman;
  no_kalman.inav_kalman_q = 0;
  const auto rt_off = inavRuntime(no_kalman);
  // a 5 Hz swing: the Kalman's departure from the PT1s' output, as a share of the swing
  auto departure = [&](double amplitude) {
    InavGyroAxis a, b;
    double err = 0, ref = 0;
    for (int i = 0; i < 4000; ++i) {
      const double x = amplitude * std::sin(2 * 3.141592653589793 * 5 * i * rt.dt_s);
      const double y = inavGyroFilter(rt, a, x, 0), z = inavGyroFilter(rt_off, b, x, 0);
      if (i >= 2000) {
        err += (y - z) * (y - z);
        ref += z * z;
      }
    }
    return std::sqrt(err / ref);
  };
  EXPECT_LT(departure(1), 0.02);
  EXPECT_GT(departure(100), 5 * departure(1));
}

// the whole core: fc.model = inav answers a roll rate with INAV's P, and with Betaflight's when
// fc.inav_rate_loop is off
TEST(InavRateLoop, TheCoreUsesItsGainsForTheInavModel) {
  auto sum_for = [](bool inav_loop) {
    VirtualFcConfig c;
    c.model = FcModel::Inav;
    c.inav_rate_loop = inav_loop;
    c.pid[0].d = 0;  // P alone: no D on the gyro's first sample
    c.inav_pid[0].d = 0;
    c.inav_kalman_q = 0;
    c.inav_gyro_anti_alias_hz = 0;
    c.inav_gyro_lpf_hz = 0;
    c.gyro_lpf_hz = 0;
    c.gyro_lpf2_hz = 0;
    const auto rt = compileFcConfig(c);
    FlightCore core(rt);
    const std::uint16_t rc[5] = {1500, 1500, 1000, 1500, 1000};
    core.receiveRc(rc, 0);
    core.setSensors({0.2, 0, 0}, {0, 0, 9.81});  // rolling right at 11.5 deg/s
    core.update(0.001);
    return core.state().mixer_in.roll * 1000;  // disarmed: the PID runs, I rests
  };
  const double rate_dps = 0.2 * 180 / 3.141592653589793;
  EXPECT_NEAR(sum_for(true), -rate_dps * 40 / 31.0, 0.5);  // P alone on the first loop
  EXPECT_NEAR(sum_for(false), -rate_dps * 45 * 0.032029, 0.5);
}

}  // namespace
