// Which task an episode flies (task.kind) and its settings: read once from the configuration,
// shared read-only; each worker makes its own task from it, since a task holds per-episode state.
#pragma once

#include <memory>
#include <string_view>
#include <variant>

#include "neatpilot/host/config/config.hpp"
#include "neatpilot/host/tasks/episode_task.hpp"
#include "neatpilot/host/tasks/hover_task.hpp"
#include "neatpilot/host/tasks/takeoff_land_task.hpp"
#include "neatpilot/host/tasks/waypoint_task.hpp"

namespace host {

using TaskSpec = std::variant<HoverTaskSpec, WaypointTaskSpec, TakeoffLandTaskSpec>;

/// task.kind: hover, waypoints or takeoff_land. ConfigError for anything else.
TaskSpec taskSpecFrom(const Config& c);
/// "hover", "waypoints", "takeoff_land".
const char* taskName(const TaskSpec& spec);
/// What "succeeded" means for this task, for reports ("succeeded: ...").
std::string successRule(const TaskSpec& spec);
/// The point a pilot starts toward: the hover target, the course's first waypoint.
sim::Vec3 firstTarget(const TaskSpec& spec);

/// `spec` and `session` must outlive the task.
std::unique_ptr<EpisodeTask> makeTask(const TaskSpec& spec, const hil::SessionSpec& session);

}  // namespace host
