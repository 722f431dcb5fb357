#include "neatpilot/host/tasks/takeoff_land_task.hpp"

#include <algorithm>

#include <cmath>
#include "neatpilot/host/config/settings_binding.hpp"

#include "neatpilot/sim/units.hpp"

namespace host {
namespace {

constexpr FieldSetting<TakeoffLandTaskSpec> kTakeoffLandFields[] = {
    {"takeoff_land.arrival_radius_m", &TakeoffLandTaskSpec::arrival_radius_m, 0.01, 10, "m",
     "takeoff_land: the climb ends within this of the hover point (scenario.target_*)"},
    {"takeoff_land.hold_s", &TakeoffLandTaskSpec::hold_s, 0, 3600, "s",
     "takeoff_land: time within arrival_radius_m of the hover point before the descent"},
    {"takeoff_land.descent_mps", &TakeoffLandTaskSpec::descent_mps, 0.05, 5, "m/s",
     "takeoff_land: how fast the target sinks during the descent"},
    {"takeoff_land.landing_speed_limit_mps", &TakeoffLandTaskSpec::landing_speed_limit_mps, 0.01,
     10, "m/s", "takeoff_land: a touchdown slower than this, then a disarm, is a landing"},
    {"takeoff_land.landing_radius_m", &TakeoffLandTaskSpec::landing_radius_m, 0.01, 100, "m",
     "takeoff_land: a landing touches down within this of the pad (horizontally)"},
    {"takeoff_land.touchdown_speed_scale_mps", &TakeoffLandTaskSpec::touchdown_speed_scale_mps,
     0.01, 100, "m/s", "takeoff_land: a touchdown this fast earns no touchdown reward"},
    {"takeoff_land.proximity_scale_m", &TakeoffLandTaskSpec::proximity_scale_m, 0.01, 1000, "m",
     "takeoff_land: proximity falls from 1 at the target to 0 at this distance"},
    {"takeoff_land.takeoff_limit_s", &TakeoffLandTaskSpec::takeoff_limit_s, 0.1, 600, "s",
     "takeoff_land: not 0.2 m up this long after arming fails the episode"},
    {"takeoff_land.flight_time_reward", &TakeoffLandTaskSpec::flight_time_reward, 0, 1e6, "",
     "takeoff_land: for the share of the episode in the air (a finished landing: all)"},
    {"takeoff_land.proximity_reward", &TakeoffLandTaskSpec::proximity_reward, 0, 1e6, "",
     "takeoff_land: for closeness to the (climbing, holding, sinking) target"},
    {"takeoff_land.stage_reward", &TakeoffLandTaskSpec::stage_reward, 0, 1e6, "",
     "takeoff_land: for each stage reached (climbed, held, touched down, disarmed)"},
    {"takeoff_land.touchdown_reward", &TakeoffLandTaskSpec::touchdown_reward, 0, 1e6, "",
     "takeoff_land: times 1 - touchdown speed / touchdown_speed_scale_mps"},
    {"takeoff_land.level_reward", &TakeoffLandTaskSpec::level_reward, 0, 1e6, "",
     "takeoff_land: for a small maximum tilt"},
    {"takeoff_land.spool_up_reward", &TakeoffLandTaskSpec::spool_up_reward, 0, 1e6, "",
     "takeoff_land: times the rotors' thrust over the weight while resting (1 once up)"},
};

}  // namespace

void appendTakeoffLandSettings(std::vector<SettingSpec>& out) {
  appendFieldSettings<TakeoffLandTaskSpec>(kTakeoffLandFields, out);
}

namespace {

// the target sinks this far below the resting height, so the pilot keeps descending to contact
constexpr double kBelowGroundM = 0.3;
// taken off: this far above the resting height (a hop of a few steps is not a takeoff)
constexpr double kTakenOffM = 0.2;

}  // namespace

TakeoffLandTaskSpec takeoffLandTaskSpecFrom(const Config& c) {
  TakeoffLandTaskSpec t;
  bindFields<TakeoffLandTaskSpec>(c, kTakeoffLandFields, t);
  t.hover_m = {c.getDouble("scenario.target_x_m"), c.getDouble("scenario.target_y_m"),
               c.getDouble("scenario.target_z_m")};
  t.ground_z_m = c.getDouble("airframe.collision_z_m") / 2;
  t.hover_rotor_speed_radps = std::sqrt(c.getDouble("airframe.mass_kg") * sim::kStandardGravity /
                                        (4 * c.getDouble("airframe.thrust_coefficient")));
  t.penalties = fitnessSpecFrom(c);
  return t;
}

void TakeoffLandTask::begin(const sim::SimState& start) {
  stage_ = Stage::Climb;
  target_ = spec_.hover_m;
  hold_s_ = 0;
  touchdown_mps_ = -1;
  touchdown_offset_m_ = -1;
  finish_s_ = -1;
  proximity_s_ = 0;
  airborne_s_ = 0;
  touched_early_ = false;
  armed_s_ = 0;
  took_off_ = false;
  spool_up_ = 0;
  touchdowns_at_begin_ = start.events.ground_touchdowns;
  distance_.reset();
  failure_ = "";
}

hil::TaskVerdict TakeoffLandTask::onStep(const hil::TaskStep& step) {
  const auto& s = step.state;
  const double d = (s.position_m - target_).norm();
  if (stage_ < Stage::Down) {
    proximity_s_ += std::max(0.0, 1.0 - d / spec_.proximity_scale_m) * step.dt_s;
    distance_.add(d, step.settled);
    took_off_ = took_off_ || s.position_m.z() >= spec_.ground_z_m + kTakenOffM;
    if (took_off_ && !s.events.on_ground) airborne_s_ += step.dt_s;
  }
  if (took_off_) {
    spool_up_ = 1;
  } else if (spec_.hover_rotor_speed_radps > 0) {
    double sq = 0;  // thrust goes with the square of rotor speed
    for (const double w : s.rotor_speed_radps) sq += w * w;
    const double hover_sq = 4 * spec_.hover_rotor_speed_radps * spec_.hover_rotor_speed_radps;
    spool_up_ = std::max(spool_up_, std::min(1.0, sq / hover_sq));
  }
  const bool touched = s.events.ground_touchdowns > touchdowns_at_begin_;
  if (s.events.boundary_exits > 0) {
    failure_ = "left the bounding box";
    return hil::TaskVerdict::Failed;
  }
  switch (stage_) {
    case Stage::Climb:
    case Stage::Hold:
      if (touched) {
        touched_early_ = true;
        failure_ = "touched the ground before the landing";
        return hil::TaskVerdict::Failed;
      }
      if (step.armed && !took_off_ && (armed_s_ += step.dt_s) >= spec_.takeoff_limit_s) {
        failure_ = "did not take off";
        return hil::TaskVerdict::Failed;
      }
      if (stage_ == Stage::Climb && d <= spec_.arrival_radius_m) stage_ = Stage::Hold;
      // the hold counts the time within the arrival radius, not the time since arriving
      if (stage_ == Stage::Hold && d <= spec_.arrival_radius_m &&
          (hold_s_ += step.dt_s) >= spec_.hold_s) {
        stage_ = Stage::Descend;
      }
      break;
    case Stage::Descend:
      if (touched) {
        touchdown_mps_ = s.events.max_impact_speed_mps;
        touchdown_offset_m_ = (s.position_m - spec_.hover_m).head<2>().norm();
        stage_ = Stage::Down;  // AUX1 goes low at the next RC frame
        break;
      }
      target_.z() =
          std::max(spec_.ground_z_m - kBelowGroundM, target_.z() - spec_.descent_mps * step.dt_s);
      break;
    case Stage::Down:
      if (!step.armed) {
        stage_ = Stage::Disarmed;
        finish_s_ = step.time_s;
        return hil::TaskVerdict::Done;
      }
      break;
    case Stage::Disarmed:
      return hil::TaskVerdict::Done;
  }
  return hil::TaskVerdict::Continue;
}

std::vector<TaskMeasure> TakeoffLandTask::measures() const {
  // stages reached: 0 climbing, 1 held, 2 descending, 3 down, 4 disarmed
  return {{"stage", static_cast<double>(stage_)},
          {"airborne_s", airborne_s_},
          {"spool_up", spool_up_},
          {"touchdown_speed_mps", touchdown_mps_},
          {"touchdown_offset_m", touchdown_offset_m_},
          {"finish_s", finish_s_}};
}

FitnessBreakdown TakeoffLandTask::score(const hil::SessionResult& r) const {
  FitnessBreakdown b;
  b.term_names = kTakeoffLandFitnessTermNames;
  const auto& e = r.events;
  const double ta = session_.duration_s;
  const bool finished = stage_ == Stage::Disarmed;
  const double after_finish_s = finished ? std::max(0.0, ta - finish_s_) : 0.0;
  // time in the air: sitting on the ground earns nothing; after the landing, all of it
  const double flown = std::clamp((airborne_s_ + after_finish_s) / ta, 0.0, 1.0);
  const bool down = stage_ >= Stage::Down;
  // the landing's touchdown, and a bounce after it, are the task's, not a crash
  b.crashed = touched_early_ || r.end == hil::SessionEnd::Diverged;
  b.left_box = e.boundary_exits > 0;
  b.completed = r.end == hil::SessionEnd::Completed && !b.crashed && !b.left_box;
  const double tilt = std::clamp(e.max_tilt_deg / session_.deflection_limit_deg, 0.0, 1.0);
  // the hold earns its share as it accumulates, so a pilot that holds longer scores more
  const double held = stage_ >= Stage::Descend ? 1.0 : std::min(1.0, hold_s_ / spec_.hold_s);
  const double stages =
      (stage_ >= Stage::Hold ? 1.0 : 0.0) + held + (down ? 1.0 : 0.0) + (finished ? 1.0 : 0.0);
  const auto& f = spec_.penalties;
  auto& t = b.terms;
  t[0] = flown * spec_.flight_time_reward;
  t[1] = std::min(1.0, (proximity_s_ + after_finish_s) / ta) * spec_.proximity_reward;
  t[2] = stages * spec_.stage_reward;
  t[3] = down ? std::max(0.0, 1.0 - touchdown_mps_ / spec_.touchdown_speed_scale_mps) *
                    spec_.touchdown_reward
              : 0.0;
  t[4] = (1.0 - tilt) * flown * spec_.level_reward;
  t[5] = spool_up_ * spec_.spool_up_reward;
  t[6] = b.crashed ? -f.crash_penalty : 0.0;
  t[7] = b.left_box ? -f.boundary_penalty : 0.0;
  t[8] = -static_cast<double>(e.deflection_events) * f.deflection_penalty;
  t[9] = -static_cast<double>(e.alignment_events) * f.alignment_penalty;
  for (std::size_t k = 0; k < kTakeoffLandFitnessTermNames.size(); ++k) b.total += t[k];
  b.succeeded = b.completed && finished && touchdown_mps_ < spec_.landing_speed_limit_mps &&
                touchdown_offset_m_ <= spec_.landing_radius_m;
  b.mean_distance_m = distance_.meanM();
  b.max_distance_m = distance_.maxM();
  b.final_distance_m = distance_.finalM();
  return b;
}

}  // namespace host
