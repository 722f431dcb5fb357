// The run loop of the NEAT core: a user writes the task (an Evaluator that scores a batch of
// genomes) and evolve() does the rest, generation by generation: evaluate, check that every
// genome got a fitness, speciate, report, breed. A Population restored from a checkpoint
// continues where it stopped.
#pragma once

#include <functional>
#include <span>

#include "neatpilot/neat/genome.hpp"
#include "neatpilot/neat/population.hpp"

namespace neat {

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  /// Sets `fitness` and `evaluated = true` on every genome of the generation (in any order, on
  /// any threads). Returns false to stop the run before this generation is bred.
  virtual bool evaluate(std::span<Genome> genomes, int generation) = 0;
};

struct EvolveCallbacks {
  /// After a generation was scored and speciated, before it breeds. Returns false to stop.
  std::function<bool(const Population&, const GenerationStats&)> on_generation;
  /// After the next generation was bred: the place for a checkpoint.
  std::function<void(const Population&)> on_bred;
};

struct EvolveResult {
  int generations = 0;   // the population's generation when evolve() returned
  bool stopped = false;  // the evaluator or a callback stopped it before `until_generation`
};

/// Runs `population` until its generation reaches `until_generation`. Throws std::logic_error
/// naming the first genome the evaluator left without a fitness.
EvolveResult evolve(Population& population, Evaluator& evaluator, int until_generation,
                    const EvolveCallbacks& callbacks = {});

/// evolve() until `solved` says so after a generation was scored (a benchmark task's run), or
/// until `until_generation`.
EvolveResult evolveUntilSolved(Population& population, Evaluator& evaluator, int until_generation,
                               const std::function<bool()>& solved);

}  // namespace neat
