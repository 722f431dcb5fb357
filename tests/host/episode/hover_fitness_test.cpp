#include <gtest/gtest.h>

#include "neatpilot/host/tasks/hover_task.hpp"

namespace {

constexpr double kDuration = 40, kDeflectionLimit = 45;

host::HoverTaskSpec spec(const host::FitnessSpec& f = {}) {
  host::HoverTaskSpec s;
  s.proximity_scale_m = 2;
  s.fitness = f;
  return s;
}

host::FitnessBreakdown score(const hil::SessionResult& r, const host::HoverMeasures& m,
                             const host::FitnessSpec& f = {}) {
  return host::hoverFitness(r, m, kDuration, kDeflectionLimit, spec(f));
}

// a measure whose last distance is `d`
host::HoverMeasures finalDistance(double d) {
  host::HoverMeasures m;
  m.distance.add(d, true);
  return m;
}

TEST(HoverFitness, CompletedEpisodeByHand) {
  hil::SessionResult r;
  r.end = hil::SessionEnd::Completed;
  r.flown_s = 40;
  auto& e = r.events;
  auto m = finalDistance(0.5);  // 1 - 0.5 / 2 = 0.75
  m.time_near_target_s = 30;    // TH / TA = 0.75
  m.time_near_altitude_s = 36;  // 0.9
  m.proximity_s = 32;           // 0.8
  e.max_tilt_deg = 9;           // 1 - 9 / 45 = 0.8
  e.deflection_events = 1;
  e.alignment_events = 2;
  const auto b = score(r, m);
  EXPECT_DOUBLE_EQ(b.terms[0], 300);          // Ft1: TF / TA = 1
  EXPECT_DOUBLE_EQ(b.terms[1], 200);          // Ft2
  EXPECT_DOUBLE_EQ(b.terms[2], 0.9 * 100);    // Ft3
  EXPECT_DOUBLE_EQ(b.terms[3], 0.75 * 500);   // Ft4, the fraction reading
  EXPECT_DOUBLE_EQ(b.terms[4], 0.8 * 200);    // Ft5
  EXPECT_DOUBLE_EQ(b.terms[5], 0.75 * 100);   // Ft6
  EXPECT_NEAR(b.terms[6], 0.8 * 120, 1e-12);  // Ft7
  EXPECT_DOUBLE_EQ(b.terms[7], 0);
  EXPECT_DOUBLE_EQ(b.terms[8], 0);
  EXPECT_DOUBLE_EQ(b.terms[9], -20);
  EXPECT_DOUBLE_EQ(b.terms[10], -40);
  EXPECT_NEAR(b.total, 300 + 200 + 90 + 375 + 160 + 75 + 96 - 20 - 40, 1e-9);
  EXPECT_TRUE(b.completed);
  EXPECT_TRUE(b.succeeded);  // hovered: 30 s of 40 >= half
  EXPECT_EQ(b.term_names.size(), 11u);
}

TEST(HoverFitness, CrashEndsTheRewardsAndCosts) {
  hil::SessionResult r;
  r.end = hil::SessionEnd::Crashed;
  r.flown_s = 10;  // a quarter of the episode
  r.events.ground_touchdowns = 1;
  auto m = finalDistance(0);
  m.time_near_target_s = 8;
  r.events.max_tilt_deg = 90;  // beyond the limit: no level reward
  const auto b = score(r, m);
  EXPECT_DOUBLE_EQ(b.terms[0], 0.25 * 300);
  EXPECT_DOUBLE_EQ(b.terms[1], 0);  // not completed
  EXPECT_DOUBLE_EQ(b.terms[3], 0.2 * 500);
  EXPECT_DOUBLE_EQ(b.terms[5], 0);  // final position only counts for a completed episode
  EXPECT_DOUBLE_EQ(b.terms[6], 0);
  EXPECT_DOUBLE_EQ(b.terms[7], -300);
  EXPECT_FALSE(b.completed);
  EXPECT_FALSE(b.succeeded);
  EXPECT_TRUE(b.crashed);
}

TEST(HoverFitness, BoundaryExitAndWeightsFromTheConfig) {
  hil::SessionResult r;
  r.end = hil::SessionEnd::Crashed;
  r.flown_s = 20;
  r.events.boundary_exits = 1;
  host::FitnessSpec f;
  f.boundary_penalty = 77;
  f.flight_time_reward = 10;
  const auto b = score(r, {}, f);
  EXPECT_DOUBLE_EQ(b.terms[8], -77);
  EXPECT_DOUBLE_EQ(b.terms[0], 5);
  EXPECT_TRUE(b.left_box);
  EXPECT_FALSE(b.crashed);
}

TEST(HoverFitness, DefaultRewardsAddUpTo1520) {
  const host::FitnessSpec f;
  EXPECT_DOUBLE_EQ(f.flight_time_reward + f.survival_reward + f.altitude_time_reward +
                       f.hover_time_reward + f.proximity_reward + f.final_position_reward +
                       f.level_reward,
                   1520);
  // and the configuration starts from the same defaults
  const auto c = host::Config();
  const auto g = host::fitnessSpecFrom(c);
  EXPECT_DOUBLE_EQ(g.hover_time_reward, f.hover_time_reward);
  EXPECT_DOUBLE_EQ(g.crash_penalty, f.crash_penalty);
}

}  // namespace
