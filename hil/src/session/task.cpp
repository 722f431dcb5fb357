#include "neatpilot/hil/session/task.hpp"

namespace hil {

const char* crashReason(const sim::SimState& state) {
  if (state.events.ground_touchdowns > 0) return "touched the ground";
  if (state.events.boundary_exits > 0) return "left the bounding box";
  return nullptr;
}

TaskVerdict HoldPoint::onStep(const TaskStep& step) {
  distance_.add((step.state.position_m - target_).norm(), step.settled);
  if (const char* why = crashReason(step.state)) {
    failure_ = why;
    return TaskVerdict::Failed;
  }
  return TaskVerdict::Continue;
}

}  // namespace hil
