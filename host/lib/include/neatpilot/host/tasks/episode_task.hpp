// A task that scores the flight it watched: what training selects on and evaluate reports.
// Each task owns its measurements (per episode, reset by begin) and its fitness terms.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "neatpilot/hil/session/session.hpp"
#include "neatpilot/hil/session/task.hpp"

namespace host {

inline constexpr std::size_t kMaxFitnessTerms = 12;

struct FitnessBreakdown {
  std::array<double, kMaxFitnessTerms> terms{};
  std::span<const std::string_view> term_names;  // the task's, one per term used
  double total = 0;
  bool completed = false;  // flew the whole episode (or finished the task) without a crash
  bool succeeded = false;  // the task's own success: hovered, flew the course, landed gently
  bool crashed = false;
  bool left_box = false;
  // distance to the point the task steered to (a course: its active waypoint), once settled
  double mean_distance_m = 0, max_distance_m = 0, final_distance_m = 0;
};

/// One named figure of a task's episode, for fly's and evaluate's reports.
struct TaskMeasure {
  std::string_view name;  // with its unit: "time_near_target_s"
  double value;
};

class EpisodeTask : public hil::Task {
 public:
  /// Before the episode's begin(): what of the task this episode varies comes from its seed.
  virtual void prepare(std::uint64_t episode_seed) { (void)episode_seed; }
  /// The episode's score, from the session's result and the task's own measurements.
  virtual FitnessBreakdown score(const hil::SessionResult& result) const = 0;
  /// The task's own figures of the last episode.
  virtual std::vector<TaskMeasure> measures() const = 0;
};

}  // namespace host
