// Where a batch of episodes flies: this process's workers (local_farm.hpp), or with MPI other
// processes as well. Results come back by job index, so where a job flew cannot change them.
#pragma once

#include <atomic>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include "neatpilot/neat/genome.hpp"

namespace host {

/// One episode of one genome: the genome's index in the batch's genomes, and the episode seed.
struct EpisodeJob {
  std::uint32_t genome = 0;
  std::uint64_t seed = 0;
  double duration_s = 0;  // > 0: the episode's length instead of the run's (a curriculum)
};

/// What scoring needs of one episode. Plain bytes, so that it crosses a process boundary as is.
struct EpisodeScore {
  double fitness = 0;
  std::uint32_t deflection_events = 0, alignment_events = 0;
  bool flown = false;  // false: the run was stopped first
  bool completed = false, succeeded = false, crashed = false, left_box = false;
  std::uint16_t worker = 0;  // the flying process's worker: on a bench, its FC's place in the list
};
static_assert(std::is_trivially_copyable_v<EpisodeScore>, "MPI sends EpisodeScore as bytes");

class EpisodeFarm {
 public:
  virtual ~EpisodeFarm() = default;
  /// Every job flown; scores by job index. A job not flown (stopped) has flown = false.
  virtual std::vector<EpisodeScore> fly(std::span<const neat::Genome> genomes,
                                        std::span<const EpisodeJob> jobs,
                                        const std::atomic<bool>* stop) = 0;
};

}  // namespace host
