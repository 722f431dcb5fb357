// Robustness evaluation: one pilot flown over many episodes (seeds it was not selected on),
// summarised the way a user decides whether to trust it: how many flights completed and succeeded,
// distance and tilt quantiles, events, FC disarms, fitness.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "neatpilot/hil/pilots/pilot.hpp"
#include "neatpilot/host/episode/episode.hpp"
#include "neatpilot/host/fc/fc_address.hpp"

namespace host {

struct EpisodeRecord {
  std::uint64_t seed = 0;
  hil::SessionEnd end = hil::SessionEnd::Completed;
  std::string reason;
  bool completed = false, succeeded = false;
  double fitness = 0;
  double mean_distance_m = 0, max_distance_m = 0, max_tilt_deg = 0, flown_s = 0;
  std::uint32_t touchdowns = 0, boundary_exits = 0, deflections = 0, alignment = 0;
};

struct RobustnessRow {
  std::string pilot;    // as given: baseline, genome:FILE, exported:DIR
  std::string variant;  // the sweep's key=value, or empty
  std::vector<EpisodeRecord> episodes;
  int completed() const;
  int succeeded() const;
  int count(hil::SessionEnd end) const;
};

/// Quantile q (0..1) of values by linear interpolation; 0 for none.
double quantile(std::vector<double> values, double q);

/// Makes a fresh pilot for one episode (each worker flies its own).
using PilotFactory = std::function<std::unique_ptr<hil::Pilot>()>;

struct EvaluationPlan {
  const Config* config = nullptr;  // the FC connection's settings
  FcAddress fc;
  bool provision = false;
  bool props_off = false;  // the user confirmed it: a real FC may arm
  int threads = 1;         // loopback only; a real-time FC flies one episode at a time
  hil::OnboardPilot* onboard = nullptr;  // an exported pilot on board the virtual FC
  int onboard_every = 1;
  const std::atomic<bool>* stop = nullptr;
  std::function<void(const EpisodeRecord&)> on_episode;
};

/// Flies `seeds` (one episode each) with pilots from `make`. Results in seed order, whatever
/// the thread count. Throws what the backend's start throws (FcNotReady, TransportError).
std::vector<EpisodeRecord> evaluateEpisodes(const EpisodeConditions& conditions,
                                            const PilotFactory& make,
                                            const std::vector<std::uint64_t>& seeds,
                                            const EvaluationPlan& plan);

EpisodeRecord recordOf(std::uint64_t seed, const EpisodeOutcome& o);

}  // namespace host
