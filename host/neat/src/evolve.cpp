#include "neatpilot/neat/evolve.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace neat {

EvolveResult evolve(Population& population, Evaluator& evaluator, int until_generation,
                    const EvolveCallbacks& callbacks) {
  EvolveResult r;
  while (population.generation() < until_generation) {
    auto& genomes = population.genomes();
    for (auto& g : genomes) g.evaluated = false;
    if (!evaluator.evaluate(genomes, population.generation())) {
      r.stopped = true;
      break;
    }
    for (const auto& g : genomes) {
      if (!g.evaluated || !std::isfinite(g.fitness)) {
        throw std::logic_error(
            "evolve: generation " + std::to_string(population.generation()) + ": genome " +
            std::to_string(g.id) +
            (g.evaluated ? " has a fitness that is not finite" : " was not evaluated"));
      }
    }
    const auto stats = population.speciate();
    if (callbacks.on_generation && !callbacks.on_generation(population, stats)) {
      r.stopped = true;
      break;
    }
    population.reproduce();
    if (callbacks.on_bred) callbacks.on_bred(population);
  }
  r.generations = population.generation();
  return r;
}

EvolveResult evolveUntilSolved(Population& population, Evaluator& evaluator, int until_generation,
                               const std::function<bool()>& solved) {
  EvolveCallbacks until;
  until.on_generation = [&](const Population&, const GenerationStats&) { return !solved(); };
  return evolve(population, evaluator, until_generation, until);
}

}  // namespace neat
