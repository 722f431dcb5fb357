// The waypoint and take-off-and-land tasks: their rules on hand-made states, and the baseline
// pilot flying each over the loopback on episodes with noise, gusts and a varied airframe.
#include <gtest/gtest.h>

#include "neatpilot/hil/pilots/baseline_pilot.hpp"
#include "neatpilot/host/episode/episode.hpp"
#include "neatpilot/host/fc/fc_connection.hpp"
#include "neatpilot/host/tasks/task_spec.hpp"

namespace {

constexpr double kDt = 0.001;

sim::SimState at(const sim::Vec3& p, double t) {
  sim::SimState s;
  s.position_m = p;
  s.time_s = t;
  return s;
}

// steps the task with the quad held at `p` for `seconds`; returns the last verdict
hil::TaskVerdict hold(hil::Task& task, const sim::Vec3& p, double& t, double seconds,
                      bool armed = true, sim::ContactEvents events = {}) {
  hil::TaskVerdict v = hil::TaskVerdict::Continue;
  for (int k = 0; k < static_cast<int>(seconds / kDt + 0.5); ++k) {
    t += kDt;
    auto s = at(p, t);
    s.events = events;
    v = task.onStep({t, kDt, s, armed, true});
    if (v != hil::TaskVerdict::Continue) break;
  }
  return v;
}

// a flight that ended as `end` after `flown_s`, having touched the ground once
hil::SessionResult flightThatTouchedDown(hil::SessionEnd end, double flown_s) {
  hil::SessionResult r;
  r.end = end;
  r.flown_s = flown_s;
  r.events.ground_touchdowns = 1;
  return r;
}

host::WaypointTaskSpec course() {
  host::WaypointTaskSpec w;
  w.course = {{2, 0, 1.5}, {2, 2, 1.5}, {0, 2, 1}};
  w.dwell_s = 0.5;
  w.arrival_radius_m = 0.3;
  w.lead_m = 1.0;
  return w;
}

TEST(CourseSetting, ParsesWaypointsAndNamesWhatIsWrong) {
  const auto c = host::parseCourse(" 1 2 3;4 5.5 -6 ; ");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[1], sim::Vec3(4, 5.5, -6));
  for (const char* bad : {"", "1 2", "1 2 3 4", "1 2 x", "1,2,3", "1 2 nan"}) {
    EXPECT_THROW(host::parseCourse(bad), host::ConfigError) << bad;
  }
  std::string many;
  for (int i = 0; i < 17; ++i) many += "0 0 1;";
  EXPECT_THROW(host::parseCourse(many), host::ConfigError);
  EXPECT_THROW(
      host::taskSpecFrom(host::Config::load({}, {"task.kind=waypoints", "waypoints.course=1 2"})),
      host::ConfigError);
  EXPECT_THROW(host::taskSpecFrom(host::Config::load({}, {"task.kind=orbit"})), host::ConfigError);
  const host::WaypointTaskSpec no_course;
  const hil::SessionSpec session;
  EXPECT_THROW(host::WaypointTask(no_course, session), std::invalid_argument);
  // a landing task starts on the ground
  EXPECT_THROW(host::episodeConditionsFrom(
                   host::Config::load({}, {"task.kind=takeoff_land", "scenario.start_z_m=1.5"})),
               host::ConfigError);
}

// the course() task, begun at the origin 1.5 m up, in 30 s episodes
class WaypointTask : public ::testing::Test {
 protected:
  void SetUp() override {
    session.duration_s = 30;
    task.prepare(1);
    task.begin(at({0, 0, 1.5}, 0));
  }
  const host::WaypointTaskSpec spec = course();
  hil::SessionSpec session;
  host::WaypointTask task{spec, session};
};

TEST_F(WaypointTask, ArrivesAfterTheDwellInTurnAndIsDoneAtTheLast) {
  // the pilot sees the first waypoint no farther than lead_m away, along the way to it
  EXPECT_NEAR((task.target() - sim::Vec3(1, 0, 1.5)).norm(), 0, 1e-12);
  double t = 0;
  EXPECT_EQ(hold(task, {2.2, 0, 1.5}, t, 0.4), hil::TaskVerdict::Continue);  // inside, too short
  EXPECT_EQ(task.arrivals(), 0u);
  hold(task, {2.5, 0, 1.5}, t, 0.1);  // outside: the dwell starts again
  EXPECT_EQ(hold(task, {2.2, 0, 1.5}, t, 0.45), hil::TaskVerdict::Continue);
  EXPECT_EQ(task.arrivals(), 0u);
  hold(task, {2.2, 0, 1.5}, t, 0.1);
  EXPECT_EQ(task.arrivals(), 1u);
  EXPECT_EQ(hold(task, {2, 2, 1.5}, t, 0.6), hil::TaskVerdict::Continue);
  EXPECT_EQ(task.arrivals(), 2u);
  EXPECT_LT(task.finishTimeS(), 0);
  EXPECT_EQ(hold(task, {0, 2.1, 1}, t, 0.6), hil::TaskVerdict::Done);
  EXPECT_EQ(task.arrivals(), 3u);
  EXPECT_NEAR(task.finishTimeS(), t, 1e-9);

  hil::SessionResult r;
  r.end = hil::SessionEnd::Completed;
  r.flown_s = t;
  const auto b = task.score(r);
  EXPECT_TRUE(b.succeeded);
  EXPECT_DOUBLE_EQ(b.terms[0], spec.flight_time_reward);  // a finished course counts as flown
  EXPECT_DOUBLE_EQ(b.terms[1], spec.arrival_reward);
  EXPECT_NEAR(b.terms[2], (1 - t / 30) * spec.course_time_reward, 1e-9);
  EXPECT_EQ(b.term_names.size(), 10u);
}

TEST_F(WaypointTask, AnUnfinishedCourseScoresItsArrivalsAndACrashFails) {
  double t = 0;
  hold(task, {2, 0, 1.5}, t, 0.6);
  sim::ContactEvents crash;
  crash.ground_touchdowns = 1;
  EXPECT_EQ(hold(task, {2, 1, 0.1}, t, 0.01, true, crash), hil::TaskVerdict::Failed);
  EXPECT_STREQ(task.failure(), "touched the ground");
  auto r = flightThatTouchedDown(hil::SessionEnd::Crashed, t);
  const auto b = task.score(r);
  EXPECT_FALSE(b.succeeded);
  EXPECT_TRUE(b.crashed);
  EXPECT_NEAR(b.terms[1], spec.arrival_reward / 3, 1e-9);
  EXPECT_DOUBLE_EQ(b.terms[2], 0);  // no course time without a finish
  EXPECT_LT(b.total, spec.arrival_reward);
}

TEST(WaypointCourse, EachEpisodeSeedMovesTheCourseTheSameWay) {
  auto spec = course();
  spec.jitter_m = 0.3;
  hil::SessionSpec session;
  host::WaypointTask a(spec, session), b(spec, session);
  a.prepare(7);
  b.prepare(7);
  const std::vector<sim::Vec3> a7(a.course().begin(), a.course().end());
  EXPECT_TRUE(std::equal(a7.begin(), a7.end(), b.course().begin()));
  b.prepare(8);
  EXPECT_FALSE(std::equal(a7.begin(), a7.end(), b.course().begin()));
  for (std::size_t i = 0; i < a7.size(); ++i) {
    EXPECT_LE((a7[i] - spec.course[i]).cwiseAbs().maxCoeff(), spec.jitter_m);
    EXPECT_GT((a7[i] - spec.course[i]).norm(), 0);
  }
}

TEST(TakeoffLandTask, ClimbsHoldsDescendsAndDisarmsAtTheTouchdown) {
  host::TakeoffLandTaskSpec spec;
  spec.hold_s = 1;
  spec.descent_mps = 0.5;
  spec.ground_z_m = 0.1;
  hil::SessionSpec session;
  session.duration_s = 25;
  host::TakeoffLandTask task(spec, session);
  sim::SimState ground = at({0, 0, 0.1}, 0);
  ground.events.on_ground = true;
  task.begin(ground);
  EXPECT_TRUE(task.armSwitchHigh());
  double t = 0;
  hold(task, {0, 0, 1.0}, t, 0.5);  // still climbing
  EXPECT_EQ(task.stage(), host::TakeoffLandTask::Stage::Climb);
  hold(task, spec.hover_m, t, 0.5);
  EXPECT_EQ(task.stage(), host::TakeoffLandTask::Stage::Hold);
  hold(task, spec.hover_m, t, 0.6);
  EXPECT_EQ(task.stage(), host::TakeoffLandTask::Stage::Descend);
  const double z0 = task.target().z();
  hold(task, spec.hover_m, t, 1.0);
  EXPECT_NEAR(z0 - task.target().z(), 0.5, 0.01);  // the target sinks at descent_mps
  hold(task, spec.hover_m, t, 10.0);
  EXPECT_NEAR(task.target().z(), spec.ground_z_m - 0.3, 1e-9);  // then stays below the ground
  sim::ContactEvents down;
  down.ground_touchdowns = 1;
  down.on_ground = true;
  down.max_impact_speed_mps = 0.3;
  EXPECT_EQ(hold(task, {0, 0, 0.1}, t, 0.01, true, down), hil::TaskVerdict::Continue);
  EXPECT_FALSE(task.armSwitchHigh());  // AUX1 goes low
  EXPECT_DOUBLE_EQ(task.touchdownSpeedMps(), 0.3);
  EXPECT_EQ(hold(task, {0, 0, 0.1}, t, 0.01, false, down), hil::TaskVerdict::Done);
  auto r = flightThatTouchedDown(hil::SessionEnd::Completed, t);
  const auto b = task.score(r);
  EXPECT_TRUE(b.succeeded);
  EXPECT_FALSE(b.crashed);         // the landing's touchdown is not a crash
  r.events.ground_touchdowns = 2;  // nor a bounce after it
  EXPECT_TRUE(task.score(r).succeeded);
  EXPECT_DOUBLE_EQ(b.terms[2], 4 * spec.stage_reward);
  EXPECT_NEAR(b.terms[3], (1 - 0.3 / spec.touchdown_speed_scale_mps) * spec.touchdown_reward, 1e-9);
}

TEST(TakeoffLandTask, ATouchdownBeforeTheDescentFailsAndAHardLandingIsNoSuccess) {
  host::TakeoffLandTaskSpec spec;
  spec.hold_s = 1;
  hil::SessionSpec session;
  session.duration_s = 25;
  host::TakeoffLandTask task(spec, session);
  task.begin(at({0, 0, 0.1}, 0));
  double t = 0;
  hold(task, spec.hover_m, t, 0.5);
  sim::ContactEvents bump;
  bump.ground_touchdowns = 1;
  EXPECT_EQ(hold(task, {0, 0, 0.1}, t, 0.01, true, bump), hil::TaskVerdict::Failed);
  EXPECT_TRUE(task.armSwitchHigh());
  hil::SessionResult crashed;
  crashed.end = hil::SessionEnd::Crashed;
  crashed.events.ground_touchdowns = 1;
  EXPECT_TRUE(task.score(crashed).crashed);

  // a whole flight that touches down at `where` at `speed`, then disarms
  auto landing = [&](const sim::Vec3& where, double speed) {
    task.begin(at({0, 0, 0.1}, 0));
    double time = 0;
    hold(task, spec.hover_m, time, 2);
    hold(task, spec.hover_m, time, 10);
    sim::ContactEvents down;
    down.ground_touchdowns = 1;
    down.max_impact_speed_mps = speed;
    hold(task, where, time, 0.01, true, down);
    hold(task, where, time, 0.01, false, down);
    hil::SessionResult r;
    r.end = hil::SessionEnd::Completed;
    r.events.ground_touchdowns = 1;
    return task.score(r).succeeded;
  };
  EXPECT_TRUE(landing({0.2, 0, 0.1}, 0.3));
  EXPECT_FALSE(landing({0, 0, 0.1}, 0.9));    // down and disarmed, but faster than 0.5 m/s
  EXPECT_FALSE(landing({0.8, 0, 0.1}, 0.2));  // gentle, but 0.8 m off the pad
}

// the baseline pilot flies both tasks on episodes with IMU noise and biases, gusts and a varied
// airframe, the way fly and train fly them
host::EpisodeOutcome flyBaseline(const std::vector<std::string>& settings, std::uint64_t seed) {
  auto all = settings;
  all.insert(all.end(), {"randomize.enabled=true", "randomize.mass_fraction=0.05",
                         "randomize.thrust_fraction=0.03", "wind.gust_sigma_mps=0.3"});
  const auto config = host::Config::load({}, all);
  const auto conditions = host::episodeConditionsFrom(config);
  auto conn = host::openFc(host::parseFcAddress("loopback"), config, false);
  host::EpisodeFlier flier(conditions, *conn);
  hil::BaselinePilot pilot(conn->loopback->runtime().config, flier.lastModel());
  return flier.fly(pilot, seed, nullptr, nullptr, nullptr);
}

TEST(BaselineFliesTasks, TheWaypointCourse) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const auto o = flyBaseline({"task.kind=waypoints", "waypoints.jitter_m=0.3",
                                "scenario.start_z_m=1.5", "scenario.duration_s=40"},
                               seed);
    EXPECT_EQ(o.session.end, hil::SessionEnd::Completed) << o.session.reason;
    EXPECT_TRUE(o.fitness.succeeded) << "seed " << seed;
    EXPECT_LT(o.session.flown_s, 40);  // done at the last arrival
  }
}

TEST(BaselineFliesTasks, TakeOffHoldAndLandGently) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const auto o = flyBaseline({"task.kind=takeoff_land", "scenario.duration_s=25"}, seed);
    EXPECT_EQ(o.session.end, hil::SessionEnd::Completed) << o.session.reason;
    EXPECT_TRUE(o.fitness.succeeded) << "seed " << seed;
    EXPECT_EQ(o.session.events.ground_touchdowns, 1u);
    EXPECT_LT(o.session.events.max_impact_speed_mps, 0.5);
  }
}

}  // namespace
