// A training run's directory: where each file lives, and the CSV files written a row per
// generation. Each CSV's columns are one table of (name, value) so that its header and its rows
// come from the same place. See README, "Run directory".
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "neatpilot/host/training/generation_tally.hpp"

namespace host {

/// One row of generations.csv.
struct GenerationRow {
  int generation = 0;  // from 1
  double best_fitness = 0, mean_fitness = 0, median_fitness = 0;
  GenerationTally tally;
  double mean_complexity = 0;
  int best_complexity = 0, species = 0;
  double compatibility_threshold = 0;
  std::int64_t evaluations = 0;  // episodes flown so far
  bool validated = false;        // the validation columns are empty without it
  double validation_fitness = 0;
  int validation_succeeded = 0, validation_completed = 0;
  // space-separated, largest species first; the ids let a reader follow a species over time
  std::string species_sizes, species_ages, species_ids;
};

/// One row of timing.csv (kept apart so that generations.csv does not depend on the machine).
struct TimingRow {
  int generation = 0;
  double wall_s = 0;
  double episodes_per_s = 0;
};

/// One row of reflights.csv (hybrid runs): a genome flown again on the bench FCs.
struct ReflightRow {
  int generation = 0;  // from 1
  int rank = 0;        // 1: the generation's best by loopback fitness
  std::int64_t genome_id = 0;
  double loopback_fitness = 0;  // as training scored it
  double bench_fitness = 0;     // the same episodes on the bench, aggregated alike
  int episodes = 0, bench_completed = 0, bench_succeeded = 0;
  std::string bench_fcs;  // each episode's FC, its place in train.reflight_fc from 1: "1 2 1"
};

class RunDirectory {
 public:
  explicit RunDirectory(const std::filesystem::path& dir) : dir_(dir) {}

  const std::filesystem::path& path() const { return dir_; }
  std::filesystem::path config() const { return dir_ / "config.ini"; }
  std::filesystem::path checkpoint() const { return dir_ / "checkpoint.json"; }
  std::filesystem::path champion() const { return dir_ / "champion.json"; }
  std::filesystem::path championTelemetry() const { return dir_ / "champion_telemetry.csv"; }
  /// The same flight as a Betaflight blackbox log.
  std::filesystem::path championBlackbox() const { return dir_ / "champion.bbl"; }
  std::filesystem::path summary() const { return dir_ / "summary.json"; }
  std::filesystem::path validationSeeds() const { return dir_ / "validation_seeds.csv"; }
  std::filesystem::path generations() const { return dir_ / "generations.csv"; }
  std::filesystem::path timing() const { return dir_ / "timing.csv"; }
  std::filesystem::path reflights() const { return dir_ / "reflights.csv"; }

  /// A new run: its CSV files with their headers only (reflights.csv in a hybrid run).
  void startCsvFiles(bool reflights) const;
  /// A resumed run: its CSV files keep their header and the rows of the first `done`
  /// generations; the rest are flown again.
  void keepCsvRows(int done, bool reflights) const;
  void append(const GenerationRow& row) const;
  void append(const TimingRow& row) const;
  void append(const ReflightRow& row) const;

  static std::string generationsHeader();
  static std::string timingHeader();
  static std::string reflightsHeader();
  static std::string format(const GenerationRow& row);
  static std::string format(const TimingRow& row);
  static std::string format(const ReflightRow& row);

 private:
  std::filesystem::path dir_;
};

}  // namespace host
