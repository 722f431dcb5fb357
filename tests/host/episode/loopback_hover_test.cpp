// The baseline pilot hovers every shipped airframe for 45 s over the loopback, with the
// configured (noisy) IMU: the reference flight every evolved pilot is compared with. The loopback
// is opened the way `neatpilot fly` opens it.
#include <gtest/gtest.h>

#include "neatpilot/hil/pilots/baseline_pilot.hpp"
#include "neatpilot/host/config/config.hpp"
#include "neatpilot/host/episode/episode.hpp"
#include "neatpilot/host/fc/fc_connection.hpp"

namespace {

host::EpisodeOutcome flyLoopback(const host::Config& config, std::uint64_t seed) {
  const auto conditions = host::episodeConditionsFrom(config);
  auto conn = host::openFc(host::parseFcAddress("loopback"), config, false);
  host::EpisodeFlier flier(conditions, *conn);
  hil::BaselinePilot pilot(conn->loopback->runtime().config, conditions.model);
  auto o = flier.fly(pilot, seed, nullptr, nullptr, nullptr);
  EXPECT_FALSE(conn->loopback->fc().core().armed());  // stop() disarmed it
  EXPECT_FALSE(conn->loopback->fc().hitlActive());    // and left HITL
  return o;
}

class BaselineHover : public ::testing::TestWithParam<const char*> {};

TEST_P(BaselineHover, StaysWithinThirtyCentimetresFor45Seconds) {
  const auto config = host::Config::load(
      {std::string(NEATPILOT_TESTDATA_DIR) + "/../../configs/airframes/" + GetParam() + ".ini"},
      {});
  for (std::uint64_t seed : {1, 2}) {
    const auto o = flyLoopback(config, seed);
    const auto& r = o.session;
    EXPECT_EQ(r.end, hil::SessionEnd::Completed) << r.reason;
    EXPECT_TRUE(r.was_armed);
    EXPECT_DOUBLE_EQ(r.flown_s, 45.0);
    EXPECT_LT(o.fitness.max_distance_m, 0.3) << GetParam() << " seed " << seed;
    EXPECT_TRUE(o.fitness.succeeded);
    EXPECT_EQ(r.events.ground_touchdowns, 0u);
    EXPECT_EQ(r.events.deflection_events, 0u);
    std::printf("%s seed %llu: mean %.3f m, max %.3f m, max tilt %.1f deg\n", GetParam(),
                static_cast<unsigned long long>(seed), o.fitness.mean_distance_m,
                o.fitness.max_distance_m, r.events.max_tilt_deg);
  }
}

INSTANTIATE_TEST_SUITE_P(Airframes, BaselineHover,
                         ::testing::Values("x500", "fpv_5inch", "crazyflie2"));

// a slow heading oscillation once took a minute to grow: long flights must hold too
TEST(BaselineHoverLong, FiveMinutesStayWithinThirtyCentimetres) {
  const auto o = flyLoopback(host::Config::load({}, {"scenario.duration_s=300"}), 3);
  EXPECT_EQ(o.session.end, hil::SessionEnd::Completed);
  EXPECT_LT(o.fitness.max_distance_m, 0.3);
  EXPECT_EQ(o.session.events.alignment_events, 0u);
}

}  // namespace
