// One training worker: its own FC connection and episode flier, reused episode after episode.
// Only the TrainingSetup is shared between workers.
#pragma once

#include <atomic>
#include <memory>

#include "neatpilot/host/episode/episode.hpp"
#include "neatpilot/host/training/training_setup.hpp"
#include "neatpilot/neat/genome.hpp"

namespace host {

class EpisodeRunner {
 public:
  /// Flies on `fc`, one of setup.fcs.
  EpisodeRunner(const TrainingSetup& setup, const FcAddress& fc);
  ~EpisodeRunner();
  EpisodeRunner(const EpisodeRunner&) = delete;
  EpisodeRunner& operator=(const EpisodeRunner&) = delete;

  /// Flies one episode. A lost link or an FC that never arms throws: training cannot go on,
  /// and scoring every episode zero would hide why.
  EpisodeOutcome fly(const neat::Genome& genome, std::uint64_t seed, hil::TelemetrySink* telemetry,
                     const std::atomic<bool>* stop);

 private:
  const TrainingSetup& setup_;
  std::unique_ptr<FcConnection> fc_;
  std::unique_ptr<EpisodeFlier> flier_;
};

}  // namespace host
