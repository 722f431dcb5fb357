#include "neatpilot/neat/xor_experiment.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "neatpilot/neat/evolve.hpp"
#include "neatpilot/neat/network.hpp"
#include "neatpilot/neat/population.hpp"

namespace neat {

NeatParams xorParams() {
  NeatParams p;
  p.population_size = 150;
  p.inputs = 2;
  p.outputs = 1;
  // three departures from the paper's rates, each measured as mean evaluations without a
  // failure: the paper's rates gave 8,895 (seeds 1-50); initial and replacement weights within
  // +-2.5 (the perturbation power of Stanley's code) 7,406 (seeds 1-50); add-connection 0.15
  // and threshold 2.0 as well 4,512 (seeds 1-100). Stanley's shipped parameter files depart
  // from the paper's text too (shared/reference/neat.md).
  p.weight_init_range = 2.5;
  p.add_connection_prob = 0.15;
  p.compatibility_threshold = 2.0;
  return p;
}

double xorFitness(const Genome& g, bool& solved, NetworkOptions network) {
  static constexpr std::array<std::array<double, 3>, 4> kCases{
      {{0, 0, 0}, {0, 1, 1}, {1, 0, 1}, {1, 1, 0}}};
  Network net(g, network);
  const std::size_t steps = network.propagation == Propagation::Synchronous
                                ? std::max<std::size_t>(1, net.steps().size())
                                : 1;
  double error = 0;
  solved = true;
  for (const auto& c : kCases) {
    net.reset();
    double out = 0;
    for (std::size_t k = 0; k < steps; ++k) {
      net.activate(std::span<const double>(c.data(), 2), std::span<double>(&out, 1));
    }
    error += std::abs(out - c[2]);
    solved = solved && ((out >= 0.5) == (c[2] > 0.5));
  }
  return (4.0 - error) * (4.0 - error);
}

namespace {

// The task as a user of the library writes it: score a generation, note the first solution
class XorEvaluator final : public Evaluator {
 public:
  XorEvaluator(int population_size, NetworkOptions network)
      : population_size_(population_size), network_(network) {}
  bool evaluate(std::span<Genome> genomes, int generation) override {
    for (std::size_t i = 0; i < genomes.size(); ++i) {
      bool solved = false;
      genomes[i].fitness = xorFitness(genomes[i], solved, network_);
      genomes[i].evaluated = true;
      if (solved && !run.solved) {
        run.solved = true;
        run.generations = generation + 1;
        run.evaluations = static_cast<std::int64_t>(population_size_) * generation +
                          static_cast<std::int64_t>(i) + 1;
        run.hidden_nodes = genomes[i].hiddenCount();
        run.enabled_connections =
            genomes[i].complexity() - static_cast<int>(genomes[i].nodes.size());
      }
    }
    return true;
  }
  XorRun run;

 private:
  int population_size_;
  NetworkOptions network_;
};

}  // namespace

XorRun runXor(const NeatParams& params, std::uint64_t seed, int max_generations,
              NetworkOptions network) {
  Population pop(params, seed);
  XorEvaluator xor_task(params.population_size, network);
  evolveUntilSolved(pop, xor_task, max_generations, [&] { return xor_task.run.solved; });
  if (xor_task.run.solved) return xor_task.run;
  XorRun run;
  run.generations = max_generations;
  run.evaluations = static_cast<std::int64_t>(params.population_size) * max_generations;
  return run;
}

XorSummary summariseXor(const std::vector<XorRun>& runs) {
  XorSummary s;
  s.runs = static_cast<int>(runs.size());
  int solved = 0;
  for (const auto& r : runs) {
    if (!r.solved) {
      ++s.failures;
      continue;
    }
    ++solved;
    s.mean_evaluations += static_cast<double>(r.evaluations);
    s.mean_generations += r.generations;
    s.mean_hidden += r.hidden_nodes;
    s.worst_evaluations = std::max(s.worst_evaluations, r.evaluations);
  }
  if (solved > 0) {
    s.mean_evaluations /= solved;
    s.mean_generations /= solved;
    s.mean_hidden /= solved;
  }
  return s;
}

}  // namespace neat
