#include "neatpilot/host/episode/evaluator_pool.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace host {

EvaluatorPool::EvaluatorPool(const TrainingSetup& setup, int workers) {
  const auto n = static_cast<std::size_t>(std::max(1, workers));
  if (fliesOnBench(setup) && n != setup.fcs.size()) {
    throw std::invalid_argument("a bench of " + std::to_string(setup.fcs.size()) +
                                " FCs has one worker each, not " + std::to_string(n));
  }
  for (std::size_t w = 0; w < n; ++w) {
    runners_.push_back(
        std::make_unique<EpisodeRunner>(setup, setup.fcs[fliesOnBench(setup) ? w : 0]));
  }
  errors_.resize(n);
  for (std::size_t w = 1; w < n; ++w) threads_.emplace_back([this, w] { workerLoop(w); });
}

EvaluatorPool::~EvaluatorPool() {
  {
    const std::lock_guard lock(mutex_);
    shutdown_ = true;
  }
  start_.notify_all();
  for (auto& t : threads_) t.join();
}

void EvaluatorPool::drain(std::size_t worker) {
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

void EvaluatorPool::workerLoop(std::size_t worker) {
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

void EvaluatorPool::run(std::size_t jobs, const Work& work) {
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
