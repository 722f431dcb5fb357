// Closed-loop throughput: physics + the virtual FC through MSP frames + the baseline pilot.
#pragma once

#include <nlohmann/json.hpp>

#include "neatpilot/host/config/config.hpp"

namespace host {

struct ClosedLoopBenchResult {
  double sim_seconds = 0;
  double x_realtime = 0;  // best of three
  double step_ns = 0;     // per physics step, everything included
  double fc_exchanges_per_s = 0;
  double episodes_per_s = 0;  // one thread, whole episodes of scenario.duration_s
};

/// Flies `sim_seconds` of 45 s hover episodes over the in-process loopback.
ClosedLoopBenchResult benchClosedLoop(const Config& config, double sim_seconds);

nlohmann::json toJson(const ClosedLoopBenchResult& r);

}  // namespace host
