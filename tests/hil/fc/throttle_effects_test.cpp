// What the throttle does to the virtual FC's rate loop (Betaflight's mixer-side parts): TPA's
// factor on D, anti-gravity's input, the dynamic low-passes and the throttle boost.
#include "neatpilot/hil/fc/throttle_effects.hpp"

#include <gtest/gtest.h>

#include "neatpilot/hil/fc/flight_math.hpp"

namespace {

using namespace hil;

TEST(ThrottleEffects, TpaTakesDOffAboveItsBreakpointAndAtSpoolUp) {
  const auto rt = compileFcConfig({});
  auto e = initialThrottleEffects(rt);
  // from power-on to the low breakpoint (1050 us: 5 %), 20 % of D off at zero throttle
  applyThrottleEffects(rt, e, 0.0, 0.0);
  EXPECT_NEAR(e.tpa_factor, 0.8, 1e-12);
  applyThrottleEffects(rt, e, 0.2, 0.001);  // passes it: the low TPA is over for good
  EXPECT_DOUBLE_EQ(e.tpa_factor, 1.0);
  applyThrottleEffects(rt, e, 0.0, 0.002);
  EXPECT_DOUBLE_EQ(e.tpa_factor, 1.0);
  // 65 % off at full throttle, linear from the breakpoint (1350 us: 35 %)
  applyThrottleEffects(rt, e, 1.0, 0.003);
  EXPECT_NEAR(e.tpa_factor, 0.35, 1e-12);
  applyThrottleEffects(rt, e, 0.675, 0.004);
  EXPECT_NEAR(e.tpa_factor, 1 - 0.325, 1e-12);
}

TEST(ThrottleEffects, ThrottleBoostAddsHalfTheThrottlesHighPass) {
  const auto rt = compileFcConfig({});
  auto e = initialThrottleEffects(rt);
  double t = 0;
  for (int i = 0; i < 1000; ++i, t += rt.dt_s) applyThrottleEffects(rt, e, 0.4, t);
  EXPECT_NEAR(applyThrottleEffects(rt, e, 0.4, t), 0.4, 1e-9);  // steady: no boost
  // a step of 0.1: half its high-pass (15 Hz PT1) on top, fading back to the stick's value
  const double first = applyThrottleEffects(rt, e, 0.5, t += rt.dt_s);
  EXPECT_NEAR(first, 0.5 + 0.5 * 0.1 * (1 - rt.throttle_boost_alpha), 1e-9);
  for (int i = 0; i < 1000; ++i) applyThrottleEffects(rt, e, 0.5, t += rt.dt_s);
  EXPECT_NEAR(applyThrottleEffects(rt, e, 0.5, t += rt.dt_s), 0.5, 1e-6);
  // off at 0
  VirtualFcConfig off;
  off.throttle_boost = 0;
  const auto rt_off = compileFcConfig(off);
  auto f = initialThrottleEffects(rt_off);
  applyThrottleEffects(rt_off, f, 0.4, 0);
  EXPECT_DOUBLE_EQ(applyThrottleEffects(rt_off, f, 0.5, 0.001), 0.5);
}

TEST(ThrottleEffects, AntiGravityFollowsFastThrottleChangesAndDecays) {
  const auto rt = compileFcConfig({});
  auto e = initialThrottleEffects(rt);
  double t = 0;
  for (int i = 0; i < 500; ++i, t += rt.dt_s) applyThrottleEffects(rt, e, 0.3, t);
  EXPECT_LT(e.anti_gravity, 1e-3);  // the spool-up from zero has faded
  // a throttle chop: its speed, low-passed, times the gain
  applyThrottleEffects(rt, e, 0.1, t += rt.dt_s);
  double peak = 0;
  for (int i = 0; i < 100; ++i) {
    applyThrottleEffects(rt, e, 0.1, t += rt.dt_s);
    peak = std::max(peak, e.anti_gravity);
  }
  EXPECT_GT(peak, 1.0);
  for (int i = 0; i < 2000; ++i) applyThrottleEffects(rt, e, 0.1, t += rt.dt_s);
  EXPECT_LT(e.anti_gravity, 1e-3 * peak);
}

TEST(ThrottleEffects, TheDynamicLowPassesFollowTheThrottleInStepsOfAPercent) {
  const auto rt = compileFcConfig({});
  auto e = initialThrottleEffects(rt);
  EXPECT_DOUBLE_EQ(e.dterm_alpha, pt1Alpha(75, rt.dt_s));
  EXPECT_DOUBLE_EQ(e.gyro_alpha, pt1Alpha(250, rt.dt_s));
  applyThrottleEffects(rt, e, 0.5, 1.0);
  // (max - min) * (t (1 - t) expo / 10 + t) + min
  EXPECT_DOUBLE_EQ(e.dterm_alpha, pt1Alpha(75 * (0.25 * 0.5 + 0.5) + 75, rt.dt_s));
  EXPECT_DOUBLE_EQ(e.gyro_alpha, pt1Alpha(250 * (0.25 * 0.5 + 0.5) + 250, rt.dt_s));
  // not again within 5 ms
  const double held = e.dterm_alpha;
  applyThrottleEffects(rt, e, 1.0, 1.004);
  EXPECT_DOUBLE_EQ(e.dterm_alpha, held);
  applyThrottleEffects(rt, e, 1.0, 1.006);
  EXPECT_DOUBLE_EQ(e.dterm_alpha, pt1Alpha(150, rt.dt_s));
}

TEST(ThrottleEffects, TheInavModelFliesNoneOfThem) {
  VirtualFcConfig c;
  c.model = FcModel::Inav;
  const auto rt = compileFcConfig(c);
  auto e = initialThrottleEffects(rt);
  EXPECT_DOUBLE_EQ(rt.gyro_alpha, 1);
  EXPECT_DOUBLE_EQ(rt.dterm_lpf2_alpha, 1);
  EXPECT_DOUBLE_EQ(rt.relax_alpha, 0);
  EXPECT_DOUBLE_EQ(applyThrottleEffects(rt, e, 0.2, 0), 0.2);
  EXPECT_DOUBLE_EQ(applyThrottleEffects(rt, e, 0.6, 0.001), 0.6);
  EXPECT_DOUBLE_EQ(e.tpa_factor, 1);
}

}  // namespace
