// Fly a course: reach each waypoint in turn and stay within the arrival radius for the dwell
// time, then the next becomes active; the episode is done at the last arrival. Each episode
// moves every waypoint by up to jitter_m per axis (from the episode's seed), so a pilot cannot
// learn one course by heart. The pilot steers to the active waypoint, seen no farther than
// lead_m away: the target offset it reads stays in the range a hover pilot knows.
//
// Terms (TA episode length; TF time flown, a finished course counting as flown to the end;
// N waypoints, A arrivals; P the integral of max(0, 1 - d / proximity_scale) to the active
// waypoint, 1 after the finish; E the mean distance from the leg between the previous and the
// active waypoint):
// - flight_time: TF / TA * flight_time_reward
// - arrivals: A / N * arrival_reward
// - course_time: finished * (1 - T_finish / TA) * course_time_reward
// - proximity: P / TA * proximity_reward
// - path_error: -min(1, E / path_error_scale_m) * path_error_penalty
// - level: (1 - tilt / limit) * TF / TA * level_reward
// - crash, boundary, deflection, alignment: the penalties of [fitness]
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "neatpilot/host/config/config.hpp"
#include "neatpilot/host/tasks/episode_task.hpp"
#include "neatpilot/host/tasks/hover_task.hpp"

namespace host {

struct WaypointTaskSpec {
  std::vector<sim::Vec3> course;  // 1 to kMaxWaypoints, world ENU
  double jitter_m = 0;
  double arrival_radius_m = 0.3;
  double dwell_s = 1.0;
  double lead_m = 1.0;
  double proximity_scale_m = 2.0;
  double path_error_scale_m = 1.0;
  double flight_time_reward = 200, arrival_reward = 600, course_time_reward = 300,
         proximity_reward = 200, level_reward = 100, path_error_penalty = 100;
  FitnessSpec penalties;  // crash, boundary, deflection and alignment penalties of [fitness]
};

inline constexpr std::size_t kMaxWaypoints = 16;

/// waypoints.course: "x y z; x y z; ..." in metres. ConfigError names what is wrong.
std::vector<sim::Vec3> parseCourse(std::string_view text);
WaypointTaskSpec waypointTaskSpecFrom(const Config& c);

inline constexpr std::array<std::string_view, 10> kWaypointFitnessTermNames{
    "flight_time", "arrivals", "course_time", "proximity",  "path_error",
    "level",       "crash",    "boundary",    "deflection", "alignment"};

class WaypointTask final : public EpisodeTask {
 public:
  /// std::invalid_argument for a course without waypoints.
  WaypointTask(const WaypointTaskSpec& spec, const hil::SessionSpec& session);
  void prepare(std::uint64_t episode_seed) override;
  void begin(const sim::SimState& start) override;
  const sim::Vec3& target() const override { return lead_; }
  hil::TaskVerdict onStep(const hil::TaskStep& step) override;
  const char* failure() const override { return failure_; }
  FitnessBreakdown score(const hil::SessionResult& result) const override;
  std::vector<TaskMeasure> measures() const override;

  /// This episode's course (after the jitter).
  std::span<const sim::Vec3> course() const { return {course_.data(), count_}; }
  std::size_t arrivals() const { return arrived_; }
  double finishTimeS() const { return finish_s_; }  // below 0 until the course is done

 private:
  void aimLead(const sim::Vec3& position);
  double meanPathErrorM() const;

  const WaypointTaskSpec& spec_;
  const hil::SessionSpec& session_;
  std::array<sim::Vec3, kMaxWaypoints> course_{};
  std::size_t count_ = 0;
  std::size_t arrived_ = 0;
  sim::Vec3 leg_start_{0, 0, 0};
  sim::Vec3 lead_{0, 0, 0};
  double dwell_s_ = 0;
  double finish_s_ = -1;
  double proximity_s_ = 0;
  double path_error_sum_ = 0;
  std::uint64_t path_samples_ = 0;
  hil::DistanceTracker distance_;
  const char* failure_ = "";
};

}  // namespace host
