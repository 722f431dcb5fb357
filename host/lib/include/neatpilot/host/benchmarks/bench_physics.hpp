// Physics throughput: one airborne quad, one thread and two, in simulated seconds per wall second.
#pragma once

#include <nlohmann/json.hpp>

#include "neatpilot/sim/airframe/airframe.hpp"
#include "neatpilot/sim/simulator.hpp"

namespace host {

struct PhysicsBenchResult {
  double sim_seconds_per_thread = 0;
  double step_ns = 0;  // one thread
  double x_realtime_1thread = 0;
  double x_realtime_2threads = 0;  // both threads together
  double thread_scaling = 0;       // two threads over one, measured in the same run
  /// The same ratio for a pure arithmetic loop that shares nothing: what this machine allows.
  double cpu_baseline_thread_scaling = 0;
};

/// Flies `sim_seconds` of a hovering quad (a yaw wobble keeps the rotors busy) on one thread,
/// then the same on each of two threads at once; three interleaved rounds, the best of each.
PhysicsBenchResult benchPhysics(const sim::AirframeModel& model, const sim::EnvironmentSpec& env,
                                double sim_seconds);

nlohmann::json toJson(const PhysicsBenchResult& r);

}  // namespace host
