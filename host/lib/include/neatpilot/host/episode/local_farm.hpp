// This process's training workers, kept for the whole run: each its own FC connection and
// episode flier (simulator and task) on the worker threads (worker_threads.hpp), handed one
// batch of episodes at a time. On a bench (several FCs outside the process) worker w flies on
// setup.fcs[w]: one episode per FC at a time. Only the TrainingSetup is shared between workers.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "neatpilot/host/episode/episode_farm.hpp"
#include "neatpilot/host/episode/worker_threads.hpp"
#include "neatpilot/host/training/training_setup.hpp"

namespace host {

class LocalFarm final : public EpisodeFarm {
 public:
  /// `workers` on the loopback; on a bench it must be the number of FCs (workersFor).
  LocalFarm(const TrainingSetup& setup, int workers);
  ~LocalFarm() override;
  LocalFarm(const LocalFarm&) = delete;
  LocalFarm& operator=(const LocalFarm&) = delete;

  std::size_t size() const { return workers_.size(); }

  /// The jobs spread over the workers.
  std::vector<EpisodeScore> fly(std::span<const neat::Genome> genomes,
                                std::span<const EpisodeJob> jobs,
                                const std::atomic<bool>* stop) override;

  /// One job on `worker`'s kit, in the caller's thread (the MPI farm runs its own batches).
  EpisodeScore flyJob(std::size_t worker, const neat::Genome& genome, std::uint64_t seed,
                      const std::atomic<bool>* stop, double duration_s = 0);

  /// One episode of `genome` on `worker`'s kit, in the caller's thread. A lost link or an FC
  /// that never arms throws: training cannot go on, and scoring every episode zero would hide
  /// why.
  EpisodeOutcome flyGenome(std::size_t worker, const neat::Genome& genome, std::uint64_t seed,
                           hil::TelemetrySink* telemetry, const std::atomic<bool>* stop,
                           double duration_s = 0);

  /// `worker`'s FC backend (what a flight log names as the FC that flew).
  const hil::FcBackend& backend(std::size_t worker) const;

  using Work = WorkerThreads::Work;
  /// Calls work(worker, job) once for every job in [0, jobs), spread over the workers, and
  /// returns when all are done. The first exception a job throws ends the batch (jobs not yet
  /// begun are skipped) and is rethrown here.
  void run(std::size_t jobs, const Work& work) { threads_.run(jobs, work); }

 private:
  struct Worker;
  static std::vector<std::unique_ptr<Worker>> openWorkers(const TrainingSetup& setup, int workers);
  const TrainingSetup& setup_;
  std::vector<std::unique_ptr<Worker>> workers_;
  WorkerThreads threads_;  // after the workers: its threads end before the workers go
};

}  // namespace host
