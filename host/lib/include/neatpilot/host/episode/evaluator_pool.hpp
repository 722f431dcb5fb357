// The training workers, kept for the whole run: one EpisodeRunner per worker (its own FC
// connection, simulator and task) on the worker threads (worker_threads.hpp), handed one batch
// of episodes at a time. On a bench (several FCs outside the process) worker w flies on
// setup.fcs[w]: one episode per FC at a time.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "neatpilot/host/episode/episode_runner.hpp"
#include "neatpilot/host/episode/worker_threads.hpp"

namespace host {

class EvaluatorPool {
 public:
  /// `workers` on the loopback; on a bench it must be the number of FCs (workersFor).
  EvaluatorPool(const TrainingSetup& setup, int workers);

  std::size_t size() const { return runners_.size(); }
  EpisodeRunner& runner(std::size_t worker) { return *runners_[worker]; }

  using Work = WorkerThreads::Work;
  /// Calls work(worker, job) once for every job in [0, jobs), spread over the workers, and
  /// returns when all are done. The first exception a job throws ends the batch (jobs not yet
  /// begun are skipped) and is rethrown here.
  void run(std::size_t jobs, const Work& work) { threads_.run(jobs, work); }

 private:
  std::vector<std::unique_ptr<EpisodeRunner>> runners_;
  WorkerThreads threads_;  // after the runners: its threads end before the runners go
};

}  // namespace host
