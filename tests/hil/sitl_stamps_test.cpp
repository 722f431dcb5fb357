#include "neatpilot/hil/sitl_stamps.hpp"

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

}  // namespace
