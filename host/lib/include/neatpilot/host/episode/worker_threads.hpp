// The project's one worker pool: threads started once and handed one batch of jobs at a time.
// The caller's thread is worker 0, so one worker means no thread at all. Training keeps one for
// the whole run (LocalFarm); evaluate makes one per row.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace host {

class WorkerThreads {
 public:
  explicit WorkerThreads(std::size_t workers);
  ~WorkerThreads();
  WorkerThreads(const WorkerThreads&) = delete;
  WorkerThreads& operator=(const WorkerThreads&) = delete;

  std::size_t size() const { return errors_.size(); }

  using Work = std::function<void(std::size_t worker, std::size_t job)>;
  /// Calls work(worker, job) once for every job in [0, jobs), spread over the workers, and
  /// returns when all are done. The first exception a job throws ends the batch (jobs not yet
  /// begun are skipped) and is rethrown here.
  void run(std::size_t jobs, const Work& work);

 private:
  void workerLoop(std::size_t worker);
  void drain(std::size_t worker);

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
  std::vector<std::thread> threads_;        // workers 1..n-1; last, so that they start last
};

}  // namespace host
