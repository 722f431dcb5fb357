// Where a batch of episodes flies: this process's worker threads, or (with MPI) other
// processes as well. Results come back by job index, so where a job flew cannot change them.
#pragma once

#include <atomic>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include "neatpilot/host/episode/evaluator_pool.hpp"
#include "neatpilot/neat/genome.hpp"

namespace host {

/// One episode of one genome: the genome's index in the batch's genomes, and the episode seed.
struct EpisodeJob {
  std::uint32_t genome = 0;
  std::uint64_t seed = 0;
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

/// One job flown on one runner.
EpisodeScore flyEpisode(EpisodeRunner& runner, const neat::Genome& genome, std::uint64_t seed,
                        const std::atomic<bool>* stop);

/// The jobs on the pool's threads.
std::vector<EpisodeScore> flyOnPool(EvaluatorPool& pool, std::span<const neat::Genome> genomes,
                                    std::span<const EpisodeJob> jobs,
                                    const std::atomic<bool>* stop);

class LocalFarm final : public EpisodeFarm {
 public:
  explicit LocalFarm(EvaluatorPool& pool) : pool_(pool) {}
  std::vector<EpisodeScore> fly(std::span<const neat::Genome> genomes,
                                std::span<const EpisodeJob> jobs,
                                const std::atomic<bool>* stop) override {
    return flyOnPool(pool_, genomes, jobs, stop);
  }

 private:
  EvaluatorPool& pool_;
};

}  // namespace host
