// What an episode asks of the pilot. The session knows how to fly (pacing, the FC link, physics,
// flight events); a task knows what the flight is for: where the pilot steers now, whether the
// FC should stay armed, and when the episode is done or failed. Tasks that score a flight for
// training live in host/ (host/tasks/); HoldPoint here serves tools and tests.
#pragma once

#include <cstdint>

#include "neatpilot/sim/sim_state.hpp"

namespace hil {

/// One physics step as a task sees it, after the step.
struct TaskStep {
  double time_s;
  double dt_s;  // the physics step
  const sim::SimState& state;
  bool armed;    // the FC's word at its last exchange
  bool settled;  // 5 s after the FC armed (a held start: from its first step): distances count
};

enum class TaskVerdict { Continue, Done, Failed };

class Task {
 public:
  virtual ~Task() = default;
  /// A new episode starts from this state.
  virtual void begin(const sim::SimState& start) = 0;
  /// Where the pilot steers now (world ENU, m).
  virtual const sim::Vec3& target() const = 0;
  /// After every physics step. Done ends the episode as completed; Failed ends it as crashed when
  /// the session ends on crashes (training), and is otherwise only remembered.
  virtual TaskVerdict onStep(const TaskStep& step) = 0;
  /// False once the task wants the FC disarmed (a landing task after touchdown): AUX1 goes low
  /// and the FC's disarm is then the task's, not a failsafe.
  virtual bool armSwitchHigh() const { return true; }
  /// Why the last Failed verdict was given.
  virtual const char* failure() const { return "the task failed"; }
};

/// Distances to a target over a flight, counted once settled.
class DistanceTracker {
 public:
  void reset() { *this = DistanceTracker{}; }
  void add(double distance_m, bool settled) {
    final_m_ = distance_m;
    if (!settled) return;
    sum_ += distance_m;
    ++samples_;
    if (distance_m > max_m_) max_m_ = distance_m;
  }
  double meanM() const { return samples_ ? sum_ / static_cast<double>(samples_) : 0.0; }
  double maxM() const { return max_m_; }
  double finalM() const { return final_m_; }

 private:
  double sum_ = 0, max_m_ = 0, final_m_ = 0;
  std::uint64_t samples_ = 0;
};

/// Hold one point: fails at a touchdown after takeoff or on leaving the box.
class HoldPoint final : public Task {
 public:
  explicit HoldPoint(const sim::Vec3& target_m) : target_(target_m) {}
  void begin(const sim::SimState&) override { distance_.reset(); }
  const sim::Vec3& target() const override { return target_; }
  TaskVerdict onStep(const TaskStep& step) override;
  const char* failure() const override { return failure_; }
  const DistanceTracker& distance() const { return distance_; }

 private:
  sim::Vec3 target_;
  DistanceTracker distance_;
  const char* failure_ = "";
};

/// The failure every flying task shares: a touchdown after takeoff or an exit from the box.
/// Null while neither has happened.
const char* crashReason(const sim::SimState& state);

}  // namespace hil
