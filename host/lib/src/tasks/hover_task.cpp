#include "neatpilot/host/tasks/hover_task.hpp"

#include <algorithm>
#include <cmath>

#include "neatpilot/host/config/settings_binding.hpp"

namespace host {
namespace {

constexpr FieldSetting<FitnessSpec> kFitnessFields[] = {
    {"fitness.flight_time_reward", &FitnessSpec::flight_time_reward, 0, 1e6, "",
     "Ft1: times the fraction of the episode flown (TF / TA)"},
    {"fitness.survival_reward", &FitnessSpec::survival_reward, 0, 1e6, "",
     "Ft2: for completing the episode without crashing or leaving the box"},
    {"fitness.altitude_time_reward", &FitnessSpec::altitude_time_reward, 0, 1e6, "",
     "Ft3: times the fraction of the episode within the hover radius of the target height"},
    {"fitness.hover_time_reward", &FitnessSpec::hover_time_reward, 0, 1e6, "",
     "Ft4: times the fraction of the episode within the hover radius (TH / TA)"},
    {"fitness.proximity_reward", &FitnessSpec::proximity_reward, 0, 1e6, "",
     "Ft5: times the mean over the episode of max(0, 1 - distance / proximity scale)"},
    {"fitness.final_position_reward", &FitnessSpec::final_position_reward, 0, 1e6, "",
     "Ft6: times (1 - final distance / proximity scale), for a completed episode"},
    {"fitness.level_reward", &FitnessSpec::level_reward, 0, 1e6, "",
     "Ft7: times (1 - max tilt / deflection limit) times TF / TA"},
    {"fitness.crash_penalty", &FitnessSpec::crash_penalty, 0, 1e6, "",
     "Ft8: subtracted when the quad touches the ground after takeoff"},
    {"fitness.boundary_penalty", &FitnessSpec::boundary_penalty, 0, 1e6, "",
     "Ft9: subtracted when the quad leaves the bounding box"},
    {"fitness.deflection_penalty", &FitnessSpec::deflection_penalty, 0, 1e6, "",
     "Ft10: subtracted per deflection event (tilt beyond scenario.deflection_limit_deg)"},
    {"fitness.alignment_penalty", &FitnessSpec::alignment_penalty, 0, 1e6, "",
     "Ft11: subtracted per alignment event (heading beyond scenario.alignment_limit_deg)"},
    {"fitness.hover_fraction", &FitnessSpec::hover_fraction, 0, 1, "",
     "a hover succeeded when it completed the episode this long near the target"},
};
constexpr FieldSetting<HoverTaskSpec> kHoverFields[] = {
    {"scenario.hover_radius_m", &HoverTaskSpec::hover_radius_m, 0.01, 100, "m",
     "within this of the target counts as near it (hover time, success)"},
    {"scenario.proximity_scale_m", &HoverTaskSpec::proximity_scale_m, 0.01, 1000, "m",
     "proximity falls from 1 at the target to 0 at this distance (fitness Ft5, Ft6)"},
};

}  // namespace

void appendHoverSettings(std::vector<SettingSpec>& out) {
  appendFieldSettings<FitnessSpec>(kFitnessFields, out);
  appendFieldSettings<HoverTaskSpec>(kHoverFields, out);
}

FitnessSpec fitnessSpecFrom(const Config& c) {
  FitnessSpec f;
  bindFields<FitnessSpec>(c, kFitnessFields, f);
  return f;
}

HoverTaskSpec hoverTaskSpecFrom(const Config& c) {
  HoverTaskSpec h;
  bindFields<HoverTaskSpec>(c, kHoverFields, h);
  h.target_m = {c.getDouble("scenario.target_x_m"), c.getDouble("scenario.target_y_m"),
                c.getDouble("scenario.target_z_m")};
  h.fitness = fitnessSpecFrom(c);
  return h;
}

hil::TaskVerdict HoverTask::onStep(const hil::TaskStep& step) {
  const sim::Vec3 offset = step.state.position_m - spec_.target_m;
  const double distance = offset.norm();
  const double dt = step.dt_s;
  if (distance <= spec_.hover_radius_m) m_.time_near_target_s += dt;
  if (std::abs(offset.z()) <= spec_.hover_radius_m) m_.time_near_altitude_s += dt;
  m_.proximity_s += std::max(0.0, 1.0 - distance / spec_.proximity_scale_m) * dt;
  m_.distance.add(distance, step.settled);
  if (const char* why = hil::crashReason(step.state)) {
    failure_ = why;
    return hil::TaskVerdict::Failed;
  }
  return hil::TaskVerdict::Continue;
}

FitnessBreakdown HoverTask::score(const hil::SessionResult& result) const {
  return hoverFitness(result, m_, session_.duration_s, session_.deflection_limit_deg, spec_);
}

std::vector<TaskMeasure> HoverTask::measures() const {
  return {{"time_near_target_s", m_.time_near_target_s},
          {"time_near_altitude_s", m_.time_near_altitude_s},
          {"proximity_s", m_.proximity_s}};
}

FitnessBreakdown hoverFitness(const hil::SessionResult& r, const HoverMeasures& m,
                              double duration_s, double deflection_limit_deg,
                              const HoverTaskSpec& spec) {
  const auto& f = spec.fitness;
  FitnessBreakdown b;
  b.term_names = kHoverFitnessTermNames;
  const auto& e = r.events;
  const double ta = duration_s;
  const double flown = std::clamp(r.flown_s / ta, 0.0, 1.0);
  b.completed =
      r.end == hil::SessionEnd::Completed && e.ground_touchdowns == 0 && e.boundary_exits == 0;
  b.crashed = e.ground_touchdowns > 0 || r.end == hil::SessionEnd::Diverged;
  b.left_box = e.boundary_exits > 0;
  const double done = b.completed ? 1.0 : 0.0;
  const double tilt = std::clamp(e.max_tilt_deg / deflection_limit_deg, 0.0, 1.0);
  const double final_proximity = std::max(0.0, 1.0 - m.distance.finalM() / spec.proximity_scale_m);
  auto& t = b.terms;
  t[0] = flown * f.flight_time_reward;
  t[1] = done * f.survival_reward;
  t[2] = m.time_near_altitude_s / ta * f.altitude_time_reward;
  t[3] = m.time_near_target_s / ta * f.hover_time_reward;
  t[4] = m.proximity_s / ta * f.proximity_reward;
  t[5] = done * final_proximity * f.final_position_reward;
  t[6] = (1.0 - tilt) * flown * f.level_reward;
  t[7] = b.crashed ? -f.crash_penalty : 0.0;
  t[8] = b.left_box ? -f.boundary_penalty : 0.0;
  t[9] = -static_cast<double>(e.deflection_events) * f.deflection_penalty;
  t[10] = -static_cast<double>(e.alignment_events) * f.alignment_penalty;
  for (std::size_t k = 0; k < kHoverFitnessTerms; ++k) b.total += t[k];
  b.succeeded = b.completed && m.time_near_target_s >= f.hover_fraction * ta;
  b.mean_distance_m = m.distance.meanM();
  b.max_distance_m = m.distance.maxM();
  b.final_distance_m = m.distance.finalM();
  return b;
}

}  // namespace host
