// The training workers, kept for the whole run: one EpisodeRunner per worker (its own FC
// connection, simulator and task), the threads started once and handed one batch of episodes
// at a time. The caller's thread is worker 0, so one worker means no thread at all. On a bench
// (several FCs outside the process) worker w flies on setup.fcs[w]: one episode per FC at a time.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "neatpilot/host/episode/episode_runner.hpp"

namespace host {

class EvaluatorPool {
 public:
  /// `workers` on the loopback; on a bench it must be the number of FCs (workersFor).
  EvaluatorPool(const TrainingSetup& setup, int workers);
  ~EvaluatorPool();
  EvaluatorPool(const EvaluatorPool&) = delete;
  EvaluatorPool& operator=(const EvaluatorPool&) = delete;

  std::size_t size() const { return runners_.size(); }
  EpisodeRunner& runner(std::size_t worker) { return *runners_[worker]; }

  using Work = std::function<void(std::size_t worker, std::size_t job)>;
  /// Calls work(worker, job) once for every job in [0, jobs), spread over the workers, and
  /// returns when all are done. The first exception a job throws ends the batch (jobs not yet
  /// begun are skipped) and is rethrown here.
  void run(std::size_t jobs, const Work& work);

 private:
  void workerLoop(std::size_t worker);
  void drain(std::size_t worker);

  std::vector<std::unique_ptr<EpisodeRunner>> runners_;
  std::vector<std::thread> threads_;  // workers 1..n-1
  std::mutex mutex_;
  std::condition_variable start_, done_;
  std::uint64_t batch_ = 0;  // counts batches handed out
  bool shutdown_ = false;
  std::size_t busy_ = 0;  // threads still on the current batch
  std::size_t jobs_ = 0;
  const Work* work_ = nullptr;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> failed_{false};
  std::vector<std::exception_ptr> errors_;  // one slot a worker
};

}  // namespace host
