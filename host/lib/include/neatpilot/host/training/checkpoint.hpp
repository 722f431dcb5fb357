// checkpoint.json: the population about to be evaluated, the champion so far, the episodes flown
// and the run's configuration, written atomically after each breeding that is due, so that an
// interrupted run resumes where it stopped and continues the same run.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "neatpilot/host/pilots/pilot_file.hpp"
#include "neatpilot/neat/population.hpp"

namespace host {

struct Champion {
  bool present = false;
  PilotFile pilot;
  // crowned by its re-flight (train.crown = reflight): its fitness on the bench
  std::optional<double> reflight_fitness;
};

struct Checkpoint {
  neat::Population::Saved population;
  Champion champion;
  std::int64_t evaluations = 0;
  std::string config_ini;  // the configuration the run was made with (empty: an older checkpoint)
};

void writeCheckpoint(const std::filesystem::path& path, const neat::Population& population,
                     const Champion& champion, std::int64_t evaluations,
                     const std::string& config_ini);

/// Throws neat::FormatError naming the file and what is wrong with it. The champion's pilot
/// gets `io`, the run's own input and output mapping.
Checkpoint readCheckpoint(const std::filesystem::path& path, const PilotIo& io);

}  // namespace host
