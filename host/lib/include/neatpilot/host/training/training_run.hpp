// A training run as state and stages. TrainingRun holds what the run knows between generations
// (its configuration, directory, population, champion and episode count); train() drives
// neat::evolve() and, for each generation, the stages below in this order:
//
//   score       every genome on the generation's common episodes   (generation_scoring.hpp)
//   validate    the best few on the held-out episodes              (generation_scoring.hpp)
//   re-fly      hybrid runs: the best few again on bench FCs       (reflight.hpp)
//   crown       the generation's best becomes the champion if it beats the one so far
//   record      the generation's rows in the run directory's CSV files
//   checkpoint  after breeding, when due                           (checkpoint.hpp)
//
// and once at the end, replay: the champion's own episode flown again and recorded.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "neatpilot/host/config/config.hpp"
#include "neatpilot/host/episode/local_farm.hpp"
#include "neatpilot/host/training/checkpoint.hpp"
#include "neatpilot/host/training/generation_scoring.hpp"
#include "neatpilot/host/training/run_directory.hpp"
#include "neatpilot/host/training/run_lock.hpp"
#include "neatpilot/host/training/trainer.hpp"
#include "neatpilot/host/training/training_setup.hpp"
#include "neatpilot/neat/population.hpp"

namespace host {

struct TrainingRun {
  /// init: a new run in options.out_dir (its config.ini, CSV headers, validation seeds and a
  /// first checkpoint), or the run there resumed from its checkpoint. Holds the directory's
  /// lock for as long as it lives.
  TrainingRun(const Config& given, const TrainOptions& options);

  const TrainOptions& options;
  const Config config;  // given, or on resume the run's own config.ini
  const std::string config_ini;
  const TrainingSetup setup;
  const int total_generations;
  const RunDirectory dir;
  const std::vector<std::uint64_t> validation_seeds;

  /// Re-flies its best genomes on bench FCs.
  bool hybrid() const { return !setup.reflight_fcs.empty(); }

  std::unique_ptr<neat::Population> population;
  Champion champion;
  std::int64_t evaluations = 0;  // episodes flown so far, validation included

 private:
  void start();
  void resume();
  std::unique_ptr<RunLock> lock_;
};

/// crown: the generation's best (on validation when the run validates, else by training
/// fitness; with train.crown = reflight, by bench fitness among `reflights`) replaces the
/// champion when it does better, and champion.json is written. The champion file carries the
/// flight it was bred for, so that it flies alone.
void crownChampion(TrainingRun& run, std::span<const neat::Genome> genomes, int generation,
                   const ValidationResult& validated, std::size_t best_index,
                   std::span<const ReflightRow> reflights);

/// record: the generation's row in generations.csv, its re-flights in reflights.csv and its
/// wall time in timing.csv (`episodes`: the training episodes it flew).
void recordGeneration(const TrainingRun& run, const neat::Population& population,
                      const GenerationReport& report, const ValidationResult& validated,
                      std::int64_t episodes);

/// replay: the champion's own episode (the first of its generation's training episodes) flown
/// again on `runner`, its telemetry written to champion_telemetry.csv and the outcome to
/// summary.json and `result`.
void replayChampion(const TrainingRun& run, LocalFarm& farm, TrainResult& result);

}  // namespace host
