#include "neatpilot/hil/fc/stick_feedforward.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

constexpr double kFrameS = 0.01;  // RC at 100 Hz
constexpr double kMaxRate = 670;

hil::VirtualFcRuntime feedforwardRuntime(double smooth_factor = 0, double boost = 0) {
  hil::VirtualFcConfig c;
  c.feedforward_smooth_factor = smooth_factor;
  c.feedforward_boost = boost;
  return hil::compileFcConfig(c);
}

// one frame: the stick at rc_command (-500 .. 500), its setpoint 1 deg/s per step
double feedforwardFrame(const hil::VirtualFcRuntime& rt, hil::StickFeedforwardAxis& s,
                        double rc_command) {
  hil::stickFeedforwardOnFrame(rt, s, rc_command, rc_command, kMaxRate, kFrameS);
  return s.per_frame;
}

// A stick moving 20 steps a frame: its speed, 2000 deg/s^2, once the two-frame average has
// both frames (no smoothing, no boost, steps above the jitter factor)
TEST(StickFeedforward, AStickMovingSteadilyGivesItsSpeed) {
  const auto rt = feedforwardRuntime();
  hil::StickFeedforwardAxis s;
  double rc = 0;
  for (int i = 0; i < 5; ++i) feedforwardFrame(rt, s, rc += 20);
  EXPECT_NEAR(feedforwardFrame(rt, s, rc += 20), 2000.0, 1e-9);
}

// A step, then the stick rests: the first repeated frame is taken for a lost update and
// extrapolated with the speed's change (as if the stick kept going), the next ones give no
// speed; the two-frame average spreads each over two frames
TEST(StickFeedforward, AStepIsExtrapolatedOnceThenFallsToZero) {
  const auto rt = feedforwardRuntime();
  hil::StickFeedforwardAxis s;
  const double speed = 100 / kFrameS;
  EXPECT_NEAR(feedforwardFrame(rt, s, 100), 0.5 * speed, 1e-9);
  EXPECT_NEAR(feedforwardFrame(rt, s, 100), 0.5 * (2 * speed + speed), 1e-9);
  EXPECT_NEAR(feedforwardFrame(rt, s, 100), 0.5 * 2 * speed, 1e-9);
  EXPECT_NEAR(feedforwardFrame(rt, s, 100), 0.0, 1e-9);
}

// Steps below the jitter factor (7) count (|step| + 1) / 8 of their speed: a slowly moving
// stick gets less feedforward than its speed, a fast one all of it
TEST(StickFeedforward, SmallStickStepsAreAttenuated) {
  const auto rt = feedforwardRuntime();
  hil::StickFeedforwardAxis slow, fast;
  double a = 0, b = 0;
  for (int i = 0; i < 6; ++i) {
    feedforwardFrame(rt, slow, a += 1);
    feedforwardFrame(rt, fast, b += 10);
  }
  EXPECT_NEAR(feedforwardFrame(rt, slow, a += 1), 100.0 * (1 + 1) / 8, 1e-9);
  EXPECT_NEAR(feedforwardFrame(rt, fast, b += 10), 1000.0, 1e-9);
}

// Smoothing delays the speed (a PT1) and the boost adds a share of its change: a ramp's start
// is below its speed with smoothing, above it with boost
TEST(StickFeedforward, SmoothingLagsAndBoostLeads) {
  const auto plain = feedforwardRuntime(), smoothed = feedforwardRuntime(65),
             boosted = feedforwardRuntime(65, 15);
  hil::StickFeedforwardAxis p, s, b;
  for (int i = 1; i <= 2; ++i) {
    feedforwardFrame(plain, p, 20.0 * i);
    feedforwardFrame(smoothed, s, 20.0 * i);
    feedforwardFrame(boosted, b, 20.0 * i);
  }
  EXPECT_LT(s.per_frame, p.per_frame);
  EXPECT_GT(b.per_frame, s.per_frame);
}

// Near the end of the stick's travel the feedforward that would push further is clipped to
// 90 times the rate left
TEST(StickFeedforward, ClippedAsTheSetpointNearsTheCurvesMaximum) {
  const auto rt = feedforwardRuntime();
  hil::StickFeedforwardAxis s;
  hil::stickFeedforwardOnFrame(rt, s, 400, 669, kMaxRate, kFrameS);
  EXPECT_NEAR(s.per_frame, 0.5 * (670 - 669) * 90, 1e-9);
  hil::stickFeedforwardOnFrame(rt, s, 500, 669.9, kMaxRate, kFrameS);
  EXPECT_NEAR(s.per_frame, 0.5 * ((670 - 669.9) * 90 + (670 - 669) * 90), 1e-9);
}

// Every loop: the angle-mode share, level_f / 100 of the stick's angle speed, reached through
// the two PT3s once the frame value holds
TEST(StickFeedforward, AngleModesShareIsLevelFOfTheAngleSpeed) {
  const auto rt = feedforwardRuntime();
  hil::StickFeedforwardAxis s;
  s.per_frame = 670;  // the stick's setpoint moves 670 deg/s^2: the angle target 60 deg/s
  double v = 0;
  for (int i = 0; i < 5000; ++i) v = hil::angleFeedforwardDps(rt, s, 0.2, kMaxRate);
  EXPECT_NEAR(v, 60.0 * rt.config.level_f / 100.0, 1e-6);
}

}  // namespace
