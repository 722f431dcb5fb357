#include "neatpilot/host/episode/evaluator_pool.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace host {
namespace {

std::vector<std::unique_ptr<EpisodeRunner>> runnersFor(const TrainingSetup& setup, int workers) {
  const auto n = static_cast<std::size_t>(std::max(1, workers));
  if (fliesOnBench(setup) && n != setup.fcs.size()) {
    throw std::invalid_argument("a bench of " + std::to_string(setup.fcs.size()) +
                                " FCs has one worker each, not " + std::to_string(n));
  }
  std::vector<std::unique_ptr<EpisodeRunner>> runners;
  for (std::size_t w = 0; w < n; ++w) {
    runners.push_back(
        std::make_unique<EpisodeRunner>(setup, setup.fcs[fliesOnBench(setup) ? w : 0]));
  }
  return runners;
}

}  // namespace

EvaluatorPool::EvaluatorPool(const TrainingSetup& setup, int workers)
    : runners_(runnersFor(setup, workers)), threads_(runners_.size()) {}

}  // namespace host
