// A training run: generations of NEAT over hover episodes, evaluated in parallel, written to a
// run directory that a later call can resume.
//
// Run directory: config.ini (the effective configuration; it alone reproduces the run),
// generations.csv (one row per generation, identical for any thread count), timing.csv (wall
// clock per generation), checkpoint.json (the population about to be evaluated, written
// atomically), champion.json (the best genome so far), champion_telemetry.csv and summary.json
// (the champion flown again at the end).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "neatpilot/host/config/config.hpp"
#include "neatpilot/host/episode/local_farm.hpp"
#include "neatpilot/host/pilots/pilot_file.hpp"
#include "neatpilot/host/tasks/task_spec.hpp"
#include "neatpilot/host/training/generation_tally.hpp"
#include "neatpilot/host/training/run_directory.hpp"
#include "neatpilot/neat/population.hpp"

namespace host {

struct GenerationReport {
  neat::GenerationStats stats;
  int generations_total = 0;
  GenerationTally tally;
  std::int64_t evaluations = 0;         // episodes flown so far in the run
  double champion_fitness = 0;          // best so far (its training fitness)
  ValidationScore champion_validation;  // with validation on: the champion's there
  ValidationScore validation_best;      // this generation's best on validation
  double wall_s = 0;                    // this generation
  double eta_s = 0;
  std::vector<ReflightRow> reflights;  // hybrid: the best genomes flown again on the bench
};

/// The time left from the latest generations' wall times: generations grow slower as pilots
/// learn to survive whole episodes, so the mean over the whole run so far reads far too low
/// early on, and the latest few predict the next ones better.
class GenerationEta {
 public:
  void add(double wall_s) { recent_[count_++ % recent_.size()] = wall_s; }
  double secondsLeft(int generations_left) const;

 private:
  std::array<double, 3> recent_{};
  std::size_t count_ = 0;
};

struct TrainOptions {
  std::string out_dir;
  bool resume = false;  // continue out_dir from its checkpoint; its config.ini is the config
  int threads = 1;      // on the loopback; a bench has one worker per FC
  int generations = 0;  // 0: train.generations; on resume it may extend the run
  const std::atomic<bool>* stop = nullptr;
  std::function<void(const GenerationReport&)> on_generation;
  /// Where the episodes fly, given the run's own workers and its configuration as INI text
  /// (MPI hands it to the other processes); empty: on the run's workers alone.
  std::function<std::unique_ptr<EpisodeFarm>(LocalFarm&, const std::string& config_ini)> make_farm;
};

struct TrainResult {
  bool interrupted = false;
  int generations_done = 0;
  int champion_generation = -1;
  double champion_fitness = 0;
  FitnessBreakdown champion_breakdown;  // of the final replay
  ValidationScore champion_validation;
  int last_succeeded = 0;
  std::int64_t evaluations = 0;
  double wall_s = 0;
};

/// `config` is ignored on resume (the run's own config.ini is used). Throws UsageError for a
/// directory that holds a run when resume is off, or none when it is on; ConfigError,
/// neat::FormatError (bad checkpoint), TransportError and FcNotReady as they come.
TrainResult train(const Config& config, const TrainOptions& options);

/// Config of an existing run directory (its config.ini).
Config runConfig(const std::string& dir);

}  // namespace host
