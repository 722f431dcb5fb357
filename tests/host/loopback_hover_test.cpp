// The baseline pilot hovers every shipped airframe for 45 s over the loopback, with the
// configured (noisy) IMU: the reference flight every evolved pilot is compared with.
#include <gtest/gtest.h>

#include "neatpilot/hil/baseline_pilot.hpp"
#include "neatpilot/hil/inav_hitl_backend.hpp"
#include "neatpilot/hil/loopback_link.hpp"
#include "neatpilot/hil/session.hpp"
#include "neatpilot/host/config.hpp"
#include "neatpilot/host/sim_config.hpp"

namespace {

class BaselineHover : public ::testing::TestWithParam<const char*> {};

TEST_P(BaselineHover, StaysWithinThirtyCentimetresFor45Seconds) {
  const auto config = host::Config::load(
      {std::string(NEATPILOT_TESTDATA_DIR) + "/../../configs/airframes/" + GetParam() + ".ini"},
      {});
  const auto model = host::airframeModelFrom(config);
  const auto env = host::environmentFrom(config);
  const auto fc_rt = hil::compileFcConfig(host::fcConfigFrom(config));
  hil::VirtualFc fc(fc_rt, true);
  hil::LoopbackLink link(fc);
  hil::InavHitlOptions o;
  o.lockstep = true;
  o.period_s = fc_rt.dt_s;
  hil::InavHitlBackend backend(link, o);
  sim::Simulator sim(model, env);
  hil::BaselinePilot pilot(fc_rt.config, model);
  for (std::uint64_t seed : {1, 2}) {
    sim::InitialPose ground;
    ground.position_m = {0, 0, model.spec.collision_box_m.z() / 2};
    sim.reset(ground, seed);
    fc.reboot();
    backend.start();
    hil::SessionSpec spec;
    spec.duration_s = 45;
    spec.target_m = {0, 0, 1.5};
    const auto r = hil::runSession(sim, backend, pilot, spec, nullptr, nullptr);
    backend.stop();
    EXPECT_EQ(r.end, hil::SessionEnd::Completed) << r.reason;
    EXPECT_TRUE(r.was_armed);
    EXPECT_LT(r.events.max_distance_after_takeoff_m, 0.3) << GetParam() << " seed " << seed;
    EXPECT_EQ(r.events.ground_touchdowns, 0u);
    EXPECT_EQ(r.events.deflection_events, 0u);
    RecordProperty(std::string("mean_error_m_seed") + std::to_string(seed),
                   std::to_string(r.events.mean_distance_after_takeoff_m));
    std::printf("%s seed %llu: mean %.3f m, max %.3f m, %.1f s within 0.3 m, max tilt %.1f deg\n",
                GetParam(), static_cast<unsigned long long>(seed),
                r.events.mean_distance_after_takeoff_m, r.events.max_distance_after_takeoff_m,
                r.events.time_near_target_s, r.events.max_tilt_deg);
  }
}

INSTANTIATE_TEST_SUITE_P(Airframes, BaselineHover,
                         ::testing::Values("x500", "fpv_5inch", "crazyflie2"));

}  // namespace

namespace {

// a slow heading oscillation once took a minute to grow: long flights must hold too
TEST(BaselineHoverLong, FiveMinutesStayWithinThirtyCentimetres) {
  const auto config = host::Config::load({}, {"scenario.duration_s=300"});
  const auto model = host::airframeModelFrom(config);
  const auto env = host::environmentFrom(config);
  const auto fc_rt = hil::compileFcConfig(host::fcConfigFrom(config));
  hil::VirtualFc fc(fc_rt, true);
  hil::LoopbackLink link(fc);
  hil::InavHitlOptions o;
  o.lockstep = true;
  o.period_s = fc_rt.dt_s;
  hil::InavHitlBackend backend(link, o);
  sim::Simulator sim(model, env);
  sim.reset(host::startPoseFrom(config, model), 3);
  hil::BaselinePilot pilot(fc_rt.config, model);
  fc.reboot();
  backend.start();
  const auto r =
      hil::runSession(sim, backend, pilot, host::sessionSpecFrom(config), nullptr, nullptr);
  backend.stop();
  EXPECT_EQ(r.end, hil::SessionEnd::Completed);
  EXPECT_LT(r.events.max_distance_after_takeoff_m, 0.3);
  EXPECT_EQ(r.events.alignment_events, 0u);
}

}  // namespace
