// Hybrid training: evolution flies on the loopback, and the best few genomes of each generation
// fly the generation's training episodes again on bench FCs (USB INAV in HITL, SITL, the
// virtual FC device). Both fitness values of each genome go side by side into reflights.csv:
// the gap between the simulation the pilot was selected in and the firmware it will fly.
#pragma once

#include <atomic>
#include <cstdint>
#include <span>
#include <vector>

#include "neatpilot/host/episode/episode_farm.hpp"
#include "neatpilot/host/training/run_directory.hpp"
#include "neatpilot/host/training/training_setup.hpp"
#include "neatpilot/neat/genome.hpp"

namespace host {

struct ReflightResult {
  bool interrupted = false;
  std::vector<ReflightRow> rows;  // best first
  std::int64_t episodes = 0;
};

/// The `setup.episodes.reflight_top` genomes with the best fitness fly the generation's training
/// episodes on `bench`. `generation` counts from 0, as scoreGeneration's does.
ReflightResult reflyBest(EpisodeFarm& bench, const TrainingSetup& setup,
                         std::span<const neat::Genome> genomes, int generation,
                         const std::atomic<bool>* stop);

}  // namespace host
