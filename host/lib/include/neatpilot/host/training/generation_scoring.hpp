// Scoring one generation: every genome flies the generation's K common episodes (on the
// farm: this process's workers, or other processes too), then the best few fly the run's
// held-out validation episodes. Results are by genome index, so the number of workers or
// processes cannot change them.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "neatpilot/host/episode/episode_farm.hpp"
#include "neatpilot/host/pilots/pilot_file.hpp"
#include "neatpilot/host/training/generation_tally.hpp"
#include "neatpilot/host/training/training_setup.hpp"
#include "neatpilot/neat/genome.hpp"

namespace host {

struct GenerationScores {
  bool interrupted = false;
  std::vector<double> fitness;  // per genome: its K episodes aggregated
  GenerationTally tally;
  std::int64_t episodes = 0;
};

GenerationScores scoreGeneration(EpisodeFarm& farm, const TrainingSetup& setup,
                                 std::span<const neat::Genome> genomes, int generation,
                                 const std::atomic<bool>* stop);

struct ValidationResult {
  bool interrupted = false;
  std::optional<std::size_t> best;  // genome index of the best on validation
  ValidationScore score;            // its score there
  std::int64_t episodes = 0;
};

/// The `count` genomes with the best fitness, best first (ties: the lower index).
std::vector<std::size_t> bestGenomes(std::span<const neat::Genome> genomes, int count);

/// One genome's episodes as one score: how many succeeded and completed, and their fitness
/// aggregated as training aggregates.
ValidationScore scoreEpisodes(std::span<const EpisodeScore> episodes, const AggregateSpec& a);

/// The `setup.episodes.validation_top` genomes with the best fitness fly every seed in `seeds`.
ValidationResult validateBest(EpisodeFarm& farm, const TrainingSetup& setup,
                              std::span<const neat::Genome> genomes,
                              const std::vector<std::uint64_t>& seeds,
                              const std::atomic<bool>* stop);

}  // namespace host
