// A task of one's own on the installed NEAT core: evolve networks whose output follows the
// larger of two inputs, then check the library's XOR. Exits 0 when both are solved.
#include <neatpilot/neat/evolve.hpp>
#include <neatpilot/neat/network.hpp>
#include <neatpilot/neat/xor_experiment.hpp>

#include <array>
#include <cmath>
#include <cstdio>

namespace {

class LargerInput final : public neat::Evaluator {
 public:
  bool evaluate(std::span<neat::Genome> genomes, int) override {
    static constexpr std::array<std::array<double, 2>, 4> kCases{
        {{0.1, 0.9}, {0.8, 0.2}, {0.6, 0.3}, {0.2, 0.7}}};
    for (auto& g : genomes) {
      neat::Network net(g);
      double error = 0;
      for (const auto& c : kCases) {
        double out = 0;
        net.reset();
        net.activate(c, std::span<double>(&out, 1));
        error += std::abs(out - std::max(c[0], c[1]));
      }
      g.fitness = 4.0 - error;
      g.evaluated = true;
      best = std::max(best, g.fitness);
    }
    return best < 3.85;  // stop once a network is close on every case
  }
  double best = 0;
};

}  // namespace

int main() {
  neat::NeatParams p;
  p.population_size = 100;
  p.inputs = 2;
  p.outputs = 1;
  neat::Population population(p, 1);
  LargerInput task;
  const auto run = neat::evolve(population, task, 300);
  std::printf("larger input: best fitness %.3f in generation %d\n", task.best, run.generations);
  const auto xor_run = neat::runXor(neat::xorParams(), 1, 200);
  std::printf("xor: %s after %lld evaluations\n", xor_run.solved ? "solved" : "not solved",
              static_cast<long long>(xor_run.evaluations));
  return task.best >= 3.85 && xor_run.solved ? 0 : 1;
}
