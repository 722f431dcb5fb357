#include "neatpilot/host/episode/worker_threads.hpp"

#include <algorithm>

namespace host {

WorkerThreads::WorkerThreads(std::size_t workers) : errors_(std::max<std::size_t>(1, workers)) {
  for (std::size_t w = 1; w < errors_.size(); ++w) {
    threads_.emplace_back([this, w] { workerLoop(w); });
  }
}

WorkerThreads::~WorkerThreads() {
  {
    const std::lock_guard lock(mutex_);
    shutdown_ = true;
  }
  start_.notify_all();
  for (auto& t : threads_) t.join();
}

void WorkerThreads::drain(std::size_t worker) {
  try {
    for (;;) {
      if (failed_.load()) return;
      const std::size_t job = next_.fetch_add(1);
      if (job >= jobs_) return;
      (*work_)(worker, job);
    }
  } catch (...) {
    errors_[worker] = std::current_exception();
    failed_.store(true);
  }
}

void WorkerThreads::workerLoop(std::size_t worker) {
  std::uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      start_.wait(lock, [&] { return shutdown_ || batch_ != seen; });
      if (shutdown_) return;
      seen = batch_;
    }
    drain(worker);
    {
      const std::lock_guard lock(mutex_);
      if (--busy_ == 0) done_.notify_all();
    }
  }
}

void WorkerThreads::run(std::size_t jobs, const Work& work) {
  {
    const std::lock_guard lock(mutex_);
    jobs_ = jobs;
    work_ = &work;
    next_.store(0);
    failed_.store(false);
    std::fill(errors_.begin(), errors_.end(), nullptr);
    busy_ = threads_.size();
    ++batch_;
  }
  start_.notify_all();
  drain(0);
  {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [&] { return busy_ == 0; });
  }
  for (const auto& e : errors_) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace host
