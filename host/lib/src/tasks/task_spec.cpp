#include "neatpilot/host/tasks/task_spec.hpp"

#include <cstdio>

namespace host {
namespace {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};

}  // namespace

TaskSpec taskSpecFrom(const Config& c) {
  const auto& kind = c.getString("task.kind");
  if (kind == "hover") return hoverTaskSpecFrom(c);
  if (kind == "waypoints") return waypointTaskSpecFrom(c);
  if (kind == "takeoff_land") return takeoffLandTaskSpecFrom(c);
  throw ConfigError("task.kind: '" + kind + "' is not hover, waypoints or takeoff_land");
}

const char* taskName(const TaskSpec& spec) {
  return std::visit(Overloaded{[](const HoverTaskSpec&) { return "hover"; },
                               [](const WaypointTaskSpec&) { return "waypoints"; },
                               [](const TakeoffLandTaskSpec&) { return "takeoff_land"; }},
                    spec);
}

std::string successRule(const TaskSpec& spec) {
  char text[160];
  std::visit(
      Overloaded{[&](const HoverTaskSpec& h) {
                   std::snprintf(
                       text, sizeof text,
                       "succeeded: completed, and %.0f %% of the episode within %.2f m of "
                       "the target",
                       h.fitness.hover_fraction * 100, h.hover_radius_m);
                 },
                 [&](const WaypointTaskSpec& w) {
                   std::snprintf(text, sizeof text,
                                 "succeeded: all %zu waypoints reached (%.2f m, %.1f s dwell), "
                                 "no crash",
                                 w.course.size(), w.arrival_radius_m, w.dwell_s);
                 },
                 [&](const TakeoffLandTaskSpec& t) {
                   std::snprintf(text, sizeof text,
                                 "succeeded: took off, held, touched down below %.2f m/s within "
                                 "%.2f m of the pad, disarmed",
                                 t.landing_speed_limit_mps, t.landing_radius_m);
                 }},
      spec);
  return text;
}

sim::Vec3 firstTarget(const TaskSpec& spec) {
  return std::visit(Overloaded{[](const HoverTaskSpec& h) { return h.target_m; },
                               [](const WaypointTaskSpec& w) { return w.course.front(); },
                               [](const TakeoffLandTaskSpec& t) { return t.hover_m; }},
                    spec);
}

std::unique_ptr<EpisodeTask> makeTask(const TaskSpec& spec, const hil::SessionSpec& session) {
  return std::visit(Overloaded{[&](const HoverTaskSpec& h) -> std::unique_ptr<EpisodeTask> {
                                 return std::make_unique<HoverTask>(h, session);
                               },
                               [&](const WaypointTaskSpec& w) -> std::unique_ptr<EpisodeTask> {
                                 return std::make_unique<WaypointTask>(w, session);
                               },
                               [&](const TakeoffLandTaskSpec& t) -> std::unique_ptr<EpisodeTask> {
                                 return std::make_unique<TakeoffLandTask>(t, session);
                               }},
                    spec);
}

}  // namespace host
