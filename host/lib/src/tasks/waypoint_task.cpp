#include "neatpilot/host/tasks/waypoint_task.hpp"

#include <algorithm>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include "neatpilot/host/config/settings_binding.hpp"

#include "neatpilot/sim/rng.hpp"

namespace host {
namespace {

constexpr FieldSetting<WaypointTaskSpec> kWaypointFields[] = {
    {"waypoints.jitter_m", &WaypointTaskSpec::jitter_m, 0, 100, "m",
     "waypoints: each episode moves every waypoint by up to this per axis"},
    {"waypoints.arrival_radius_m", &WaypointTaskSpec::arrival_radius_m, 0.01, 10, "m",
     "waypoints: within this of a waypoint for dwell_s is an arrival"},
    {"waypoints.dwell_s", &WaypointTaskSpec::dwell_s, 0, 600, "s",
     "waypoints: time within arrival_radius_m that counts as an arrival"},
    {"waypoints.lead_m", &WaypointTaskSpec::lead_m, 0.05, 1000, "m",
     "waypoints: the pilot sees the active waypoint no farther away than this"},
    {"waypoints.proximity_scale_m", &WaypointTaskSpec::proximity_scale_m, 0.01, 1000, "m",
     "waypoints: proximity falls from 1 at the waypoint to 0 at this distance"},
    {"waypoints.path_error_scale_m", &WaypointTaskSpec::path_error_scale_m, 0.01, 1000, "m",
     "waypoints: a mean distance from the leg this large costs the whole penalty"},
    {"waypoints.flight_time_reward", &WaypointTaskSpec::flight_time_reward, 0, 1e6, "",
     "waypoints: for the share of the episode flown (a finished course: all)"},
    {"waypoints.arrival_reward", &WaypointTaskSpec::arrival_reward, 0, 1e6, "",
     "waypoints: times the share of waypoints reached"},
    {"waypoints.course_time_reward", &WaypointTaskSpec::course_time_reward, 0, 1e6, "",
     "waypoints: times 1 - finish time / episode length, for a finished course"},
    {"waypoints.proximity_reward", &WaypointTaskSpec::proximity_reward, 0, 1e6, "",
     "waypoints: for closeness to the active waypoint (1 after the finish)"},
    {"waypoints.level_reward", &WaypointTaskSpec::level_reward, 0, 1e6, "",
     "waypoints: for a small maximum tilt"},
    {"waypoints.path_error_penalty", &WaypointTaskSpec::path_error_penalty, 0, 1e6, "",
     "waypoints: times the mean distance from the leg over path_error_scale_m (at most 1)"},
};

}  // namespace

void appendWaypointSettings(std::vector<SettingSpec>& out) {
  appendFieldSettings<WaypointTaskSpec>(kWaypointFields, out);
}

namespace {

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// the distance from p to the segment a-b
double segmentDistance(const sim::Vec3& p, const sim::Vec3& a, const sim::Vec3& b) {
  const sim::Vec3 ab = b - a;
  const double len_sq = ab.squaredNorm();
  const double u = len_sq > 0 ? std::clamp((p - a).dot(ab) / len_sq, 0.0, 1.0) : 0.0;
  return (p - (a + u * ab)).norm();
}

}  // namespace

std::vector<sim::Vec3> parseCourse(std::string_view text) {
  std::vector<sim::Vec3> course;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const auto semi = std::min(text.find(';', pos), text.size());
    const auto item = trimmed(text.substr(pos, semi - pos));
    pos = semi + 1;
    if (item.empty()) continue;
    std::array<double, 3> v{};
    std::size_t got = 0;
    std::string_view rest = item;
    while (!(rest = trimmed(rest)).empty()) {
      if (got == 3) throw ConfigError("'" + std::string(item) + "' has more than x y z");
      const auto r = std::from_chars(rest.data(), rest.data() + rest.size(), v[got]);
      if (r.ec != std::errc{} || !std::isfinite(v[got]) ||
          (r.ptr != rest.data() + rest.size() && *r.ptr != ' ' && *r.ptr != '\t')) {
        throw ConfigError("'" + std::string(item) + "' is not three numbers x y z");
      }
      rest.remove_prefix(static_cast<std::size_t>(r.ptr - rest.data()));
      ++got;
    }
    if (got != 3) throw ConfigError("'" + std::string(item) + "' is not three numbers x y z");
    course.emplace_back(v[0], v[1], v[2]);
  }
  if (course.empty()) throw ConfigError("the course has no waypoint");
  if (course.size() > kMaxWaypoints) {
    throw ConfigError("the course has " + std::to_string(course.size()) + " waypoints; at most " +
                      std::to_string(kMaxWaypoints));
  }
  return course;
}

WaypointTaskSpec waypointTaskSpecFrom(const Config& c) {
  WaypointTaskSpec w;
  bindFields<WaypointTaskSpec>(c, kWaypointFields, w);
  try {
    w.course = parseCourse(c.getString("waypoints.course"));
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("waypoints.course: ") + e.what());
  }
  // a waypoint outside the flight's box could never be reached: the quad leaves it first
  const char* axes[] = {"x", "y", "z"};
  for (const auto& p : w.course) {
    for (int a = 0; a < 3; ++a) {
      const double lo = c.getDouble(std::string("bounds.min_") + axes[a] + "_m");
      const double hi = c.getDouble(std::string("bounds.max_") + axes[a] + "_m");
      if (p[a] < lo || p[a] > hi) {
        char text[160];
        std::snprintf(text, sizeof text,
                      "waypoints.course: %g %g %g lies outside the bounds box (%s %g .. %g m)",
                      p.x(), p.y(), p.z(), axes[a], lo, hi);
        throw ConfigError(text);
      }
    }
  }
  w.penalties = fitnessSpecFrom(c);
  return w;
}

WaypointTask::WaypointTask(const WaypointTaskSpec& spec, const hil::SessionSpec& session)
    : spec_(spec), session_(session), count_(std::min(spec.course.size(), kMaxWaypoints)) {
  if (count_ == 0) throw std::invalid_argument("a waypoint course needs a waypoint");
  std::copy_n(spec.course.begin(), count_, course_.begin());
}

void WaypointTask::prepare(std::uint64_t episode_seed) {
  std::copy_n(spec_.course.begin(), count_, course_.begin());
  if (spec_.jitter_m <= 0) return;
  sim::Rng rng(sim::deriveSeed(episode_seed, {sim::kStreamTask}));
  for (std::size_t i = 0; i < count_; ++i) {
    for (int a = 0; a < 3; ++a) course_[i][a] += rng.uniform(-spec_.jitter_m, spec_.jitter_m);
  }
}

void WaypointTask::begin(const sim::SimState& start) {
  arrived_ = 0;
  leg_start_ = start.position_m;
  dwell_s_ = 0;
  finish_s_ = -1;
  proximity_s_ = 0;
  path_error_sum_ = 0;
  path_samples_ = 0;
  distance_.reset();
  failure_ = "";
  aimLead(start.position_m);
}

void WaypointTask::aimLead(const sim::Vec3& position) {
  const sim::Vec3 offset = course_[std::min(arrived_, count_ - 1)] - position;
  const double d = offset.norm();
  lead_ = position + offset * (d > spec_.lead_m ? spec_.lead_m / d : 1.0);
}

hil::TaskVerdict WaypointTask::onStep(const hil::TaskStep& step) {
  const auto& p = step.state.position_m;
  if (arrived_ < count_) {
    const sim::Vec3& active = course_[arrived_];
    const double d = (p - active).norm();
    proximity_s_ += std::max(0.0, 1.0 - d / spec_.proximity_scale_m) * step.dt_s;
    path_error_sum_ += segmentDistance(p, leg_start_, active);
    ++path_samples_;
    distance_.add(d, step.settled);
    dwell_s_ = d <= spec_.arrival_radius_m && step.armed ? dwell_s_ + step.dt_s : 0.0;
    if (dwell_s_ >= spec_.dwell_s) {
      leg_start_ = active;
      dwell_s_ = 0;
      if (++arrived_ == count_) finish_s_ = step.time_s;
    }
  }
  if (const char* why = hil::crashReason(step.state)) {
    failure_ = why;
    return hil::TaskVerdict::Failed;
  }
  if (arrived_ == count_) return hil::TaskVerdict::Done;
  aimLead(p);
  return hil::TaskVerdict::Continue;
}

double WaypointTask::meanPathErrorM() const {
  return path_samples_ ? path_error_sum_ / static_cast<double>(path_samples_) : 0.0;
}

std::vector<TaskMeasure> WaypointTask::measures() const {
  return {{"waypoints", static_cast<double>(count_)},
          {"arrivals", static_cast<double>(arrived_)},
          {"finish_s", finish_s_},
          {"mean_path_error_m", meanPathErrorM()}};
}

FitnessBreakdown WaypointTask::score(const hil::SessionResult& r) const {
  FitnessBreakdown b;
  b.term_names = kWaypointFitnessTermNames;
  const auto& e = r.events;
  const double ta = session_.duration_s;
  const bool finished = arrived_ == count_;
  // a finished course counts as flown to the end, so finishing early costs nothing
  const double flown = finished ? 1.0 : std::clamp(r.flown_s / ta, 0.0, 1.0);
  b.completed =
      r.end == hil::SessionEnd::Completed && e.ground_touchdowns == 0 && e.boundary_exits == 0;
  b.crashed = e.ground_touchdowns > 0 || r.end == hil::SessionEnd::Diverged;
  b.left_box = e.boundary_exits > 0;
  const double tilt = std::clamp(e.max_tilt_deg / session_.deflection_limit_deg, 0.0, 1.0);
  const double after_finish_s = finished ? std::max(0.0, ta - finish_s_) : 0.0;
  const double path_error = meanPathErrorM();
  const auto& f = spec_.penalties;
  auto& t = b.terms;
  t[0] = flown * spec_.flight_time_reward;
  t[1] = static_cast<double>(arrived_) / static_cast<double>(count_) * spec_.arrival_reward;
  t[2] = finished ? std::max(0.0, 1.0 - finish_s_ / ta) * spec_.course_time_reward : 0.0;
  t[3] = std::min(1.0, (proximity_s_ + after_finish_s) / ta) * spec_.proximity_reward;
  t[4] = -std::min(1.0, path_error / spec_.path_error_scale_m) * spec_.path_error_penalty;
  t[5] = (1.0 - tilt) * flown * spec_.level_reward;
  t[6] = b.crashed ? -f.crash_penalty : 0.0;
  t[7] = b.left_box ? -f.boundary_penalty : 0.0;
  t[8] = -static_cast<double>(e.deflection_events) * f.deflection_penalty;
  t[9] = -static_cast<double>(e.alignment_events) * f.alignment_penalty;
  for (std::size_t k = 0; k < kWaypointFitnessTermNames.size(); ++k) b.total += t[k];
  b.succeeded = b.completed && finished;
  b.mean_distance_m = distance_.meanM();
  b.max_distance_m = distance_.maxM();
  b.final_distance_m = distance_.finalM();
  return b;
}

}  // namespace host
