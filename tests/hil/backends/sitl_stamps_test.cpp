#include "neatpilot/hil/backends/sitl_stamps.hpp"

#include <gtest/gtest.h>

namespace {

using namespace std::chrono_literals;
using Clock = hil::SitlStamps::Clock;

TEST(SitlStamps, FollowTheRealClockTimesTheSpeed) {
  hil::SitlStamps s;
  const auto t0 = Clock::time_point{} + 100s;
  s.start(t0, 1.0);
  EXPECT_NEAR(s.next(t0 + 2ms), 0.002, 1e-9);
  s.setSpeed(t0 + 4ms, 3.0);
  EXPECT_NEAR(s.next(t0 + 6ms), 0.004 + 3 * 0.002, 1e-9);
  EXPECT_NEAR(s.current(t0 + 8ms), 0.016, 1e-9);
}

// after an unanswered packet, the next fdm step is one SITL leaves out of its rate estimate
// (20 ms or more); the one after is a normal step again, and RC stamps never take the jump
TEST(SitlStamps, StepPastSitlsRateEstimateAfterAMissedAnswer) {
  hil::SitlStamps s;
  const auto t0 = Clock::time_point{} + 5s;
  s.start(t0, 1.0);
  const double before = s.next(t0 + 2ms);
  s.replyMissed();
  const double rc = s.current(t0 + 7ms);
  EXPECT_NEAR(rc - before, 0.005, 1e-9);
  const double after = s.next(t0 + 12ms);
  EXPECT_GE(after - before, 0.02);
  EXPECT_NEAR(after - before, 0.010 + hil::SitlStamps::kRateSkipS, 1e-9);
  EXPECT_NEAR(s.next(t0 + 14ms) - after, 0.002, 1e-9);
  // the stamps never go back, across a restart for the next episode too
  s.start(t0 + 20s, 1.0);
  EXPECT_GT(s.next(t0 + 20s + 2ms), after);
}

// at 1x the flight's packets all step past SITL's rate estimate, back to back or not, so its
// clock keeps the rate set-up left it at; set-up itself (after start) uses real stamps
TEST(SitlStamps, AtOneXEveryFlightStepLeavesSitlsRateAlone) {
  hil::SitlStamps s;
  const auto t0 = Clock::time_point{} + 1s;
  s.start(t0, 1.0);
  EXPECT_FALSE(s.rateFrozen());
  const double setup = s.next(t0 + 15ms);
  EXPECT_NEAR(setup, 0.015, 1e-9);
  s.setSpeed(t0 + 16ms, 1.0);
  EXPECT_TRUE(s.rateFrozen());
  double last = s.next(t0 + 18ms);
  EXPECT_GE(last - setup, 0.02);
  for (const auto gap : {2ms, 0ms, 1ms, 30ms}) {
    const auto now = t0 + 18ms + gap;
    const double stamp = s.next(now);
    EXPECT_GE(stamp - last, 0.02);
    last = stamp;
  }
  s.start(t0 + 10s, 1.0);  // the next episode's set-up learns the rate again
  EXPECT_FALSE(s.rateFrozen());
  s.setSpeed(t0 + 10s, 2.0);
  EXPECT_FALSE(s.rateFrozen());
}

}  // namespace
