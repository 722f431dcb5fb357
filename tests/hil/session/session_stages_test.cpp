// The session loop's stages alone: the RC frame, the flight events and the exchange timing.
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>

#include "neatpilot/hil/session/session.hpp"
#include "neatpilot/hil/session/session_stages.hpp"
#include "neatpilot/sim/units.hpp"

namespace {

sim::Quat rolled(double roll_deg) {
  return sim::quatFromEuler({roll_deg / sim::kRadToDeg, 0.0, 0.0});
}

sim::Quat yawed(double yaw_deg) {
  return sim::quatFromEuler({0.0, 0.0, yaw_deg / sim::kRadToDeg});
}

TEST(SessionStages, TheRcFrameIsAetrWithAuxSwitchesAndClampedSticks) {
  hil::Sticks sticks;
  sticks.roll_us = 1400.4;
  sticks.pitch_us = 2600;  // past the stick's end
  sticks.yaw_us = 900;
  const auto frame = hil::rcFrame(sticks, 1234.6, true, false);
  EXPECT_EQ(frame[0], 1400);
  EXPECT_EQ(frame[1], 2000);
  EXPECT_EQ(frame[2], 1235);
  EXPECT_EQ(frame[3], 1000);
  EXPECT_EQ(frame[4], 2000);  // AUX1: arm
  EXPECT_EQ(frame[5], 1000);  // AUX2: no network in the firmware
  EXPECT_EQ(hil::rcFrame(sticks, 1000, false, true)[5], 2000);
}

// the events of a flight through these attitudes, with limits of 45 deg tilt and 30 heading
hil::FlightEvents eventsThrough(std::initializer_list<sim::Quat> attitudes) {
  hil::FlightEventTracker events(45, 30);
  for (const auto& q : attitudes) events.add(q);
  hil::FlightEvents e;
  events.fill(e);
  return e;
}

TEST(SessionStages, ATiltPastTheLimitCountsOncePerCrossing) {
  const auto e = eventsThrough(
      {rolled(0), rolled(20), rolled(50), rolled(60), rolled(30), rolled(50), rolled(10)});
  EXPECT_EQ(e.deflection_events, 2u);
  EXPECT_EQ(e.alignment_events, 0u);
  EXPECT_NEAR(e.max_tilt_deg, 60.0, 1e-9);
}

TEST(SessionStages, AHeadingAwayFromTheStartCountsOncePerCrossing) {
  // 170 deg: the nose points back west, past the limit whichever way it turned
  const auto e = eventsThrough(
      {yawed(0), yawed(25), yawed(35), yawed(40), yawed(-10), yawed(-31), yawed(170), yawed(0)});
  EXPECT_EQ(e.alignment_events, 2u);
  EXPECT_EQ(e.deflection_events, 0u);
  EXPECT_NEAR(e.max_tilt_deg, 0.0, 1e-6);
}

TEST(SessionStages, ExchangeTimingLeavesOutTheFirstPeriodAndNeedsTwoExchanges) {
  hil::ExchangeTiming timing;
  hil::SessionResult r;
  timing.add(5.0, 1.0);  // the first: its period runs from the loop's start, not an exchange
  timing.fill(r);
  EXPECT_EQ(r.exchange_hz, 0.0);  // one exchange has no rate
  timing.add(0.010, 2.0);
  timing.add(0.010, 3.0);
  timing.add(0.010, 2.0);
  timing.fill(r);
  EXPECT_NEAR(r.exchange_hz, 100.0, 1e-9);
  EXPECT_NEAR(r.exchange_jitter_ms, 0.0, 1e-6);
  EXPECT_NEAR(r.exchange_latency_ms, 2.0, 1e-12);
}

TEST(SessionStages, ExchangeJitterIsTheSpreadOfThePeriods) {
  hil::ExchangeTiming timing;
  timing.add(0, 0);
  timing.add(0.008, 0);
  timing.add(0.012, 0);
  hil::SessionResult r;
  timing.fill(r);
  EXPECT_NEAR(r.exchange_hz, 100.0, 1e-9);
  EXPECT_NEAR(r.exchange_jitter_ms, 2.0, 1e-9);
}

}  // namespace
