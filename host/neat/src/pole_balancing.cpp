#include "neatpilot/neat/pole_balancing.hpp"

#include <algorithm>
#include <cmath>

#include "neatpilot/neat/evolve.hpp"
#include "neatpilot/neat/population.hpp"

namespace neat {
namespace {

// Wieland's double pole as Stanley's NEAT code sets it up: half-lengths of the poles, masses,
// hinge friction; gravity negative, as the equations are written
constexpr double kGravity = -9.8, kCartMass = 1.0, kHingeFriction = 0.000002;
constexpr std::array<double, 2> kPoleMass{0.1, 0.01}, kPoleHalfLength{0.5, 0.05};
constexpr double kForceMax = 10.0, kStepS = 0.01;
constexpr double kTrackHalfM = 2.4, kFallRad = 0.628329;  // 36 degrees
constexpr int kSolvedSteps = 100000, kGruauSteps = 1000, kJiggleSteps = 100;
constexpr int kGeneralisationSteps = 1000, kGeneralisationNeeded = 200;

CartState derivatives(const CartState& s, double force) {
  double fi = 0, mi = 0;
  std::array<double, 2> friction{}, gsin{}, cosine{};
  for (std::size_t p = 0; p < 2; ++p) {
    const double theta = s[2 + 2 * p], rate = s[3 + 2 * p];
    const double ml = kPoleHalfLength[p] * kPoleMass[p];
    cosine[p] = std::cos(theta);
    gsin[p] = kGravity * std::sin(theta);
    friction[p] = kHingeFriction * rate / ml;
    fi += ml * rate * rate * std::sin(theta) +
          0.75 * kPoleMass[p] * cosine[p] * (friction[p] + gsin[p]);
    mi += kPoleMass[p] * (1 - 0.75 * cosine[p] * cosine[p]);
  }
  const double x_acc = (force + fi) / (mi + kCartMass);
  CartState d{s[1], x_acc, s[3], 0, s[5], 0};
  for (std::size_t p = 0; p < 2; ++p) {
    d[3 + 2 * p] = -0.75 * (x_acc * cosine[p] + gsin[p] + friction[p]) / kPoleHalfLength[p];
  }
  return d;
}

CartState along(const CartState& s, const CartState& d, double h) {
  CartState out;
  for (std::size_t i = 0; i < s.size(); ++i) out[i] = s[i] + h * d[i];
  return out;
}

// what the network sees: positions and speeds scaled to about -1..1, or the positions alone
std::size_t observe(const CartState& s, PoleTask task, std::array<double, 6>& in) {
  if (task == PoleTask::WithVelocities) {
    in = {s[0] / 4.8, s[1] / 2, s[2] / 0.52, s[3] / 2, s[4] / 0.52, s[5] / 2};
    return 6;
  }
  in = {s[0] / 4.8, s[2] / 0.52, s[4] / 0.52, 0, 0, 0};
  return 3;
}

// flies the cart from `start` until it fails or `max_steps`, calling `each` with the state
// after every decision
template <typename Each>
int fly(const Genome& g, PoleTask task, const CartState& start, int max_steps,
        NetworkOptions network, Each&& each) {
  Network net(g, network);
  DoublePoleCart cart(start);
  std::array<double, 6> in{};
  double out = 0;
  for (int step = 0; step < max_steps; ++step) {
    const auto n = observe(cart.state(), task, in);
    net.activate(std::span<const double>(in.data(), n), std::span<double>(&out, 1));
    cart.push(out);
    if (cart.failed()) return step;
    each(cart.state());
  }
  return max_steps;
}

class PoleEvaluator final : public Evaluator {
 public:
  PoleEvaluator(PoleTask task, int population_size, NetworkOptions network)
      : task_(task), population_size_(population_size), network_(network) {}

  bool evaluate(std::span<Genome> genomes, int generation) override {
    const bool velocities = task_ == PoleTask::WithVelocities;
    for (std::size_t i = 0; i < genomes.size(); ++i) {
      auto& g = genomes[i];
      if (velocities) {
        const int steps = balanceSteps(g, task_, standardStart(), kSolvedSteps, network_);
        g.fitness = steps;
        if (steps >= kSolvedSteps && !run.solved) {
          solve(g, generation, static_cast<std::int64_t>(i) + 1);
        }
      } else {
        g.fitness = gruauFitness(g, network_);
      }
      g.evaluated = true;
    }
    if (!velocities && !run.solved) {
      // the generation's best must hold the poles long and from most start states
      const auto best =
          std::max_element(genomes.begin(), genomes.end(),
                           [](const Genome& a, const Genome& b) { return a.fitness < b.fitness; });
      if (balanceSteps(*best, task_, standardStart(), kSolvedSteps, network_) >= kSolvedSteps) {
        const int score = generalisationScore(*best, task_, network_);
        if (score >= kGeneralisationNeeded) {
          solve(*best, generation, static_cast<std::int64_t>(genomes.size()));
          run.generalisation = score;
        }
      }
    }
    return true;
  }

  PoleRun run;

 private:
  void solve(const Genome& g, int generation, std::int64_t scored_in_generation) {
    run.solved = true;
    run.generations = generation + 1;
    run.evaluations =
        static_cast<std::int64_t>(population_size_) * generation + scored_in_generation;
    run.hidden_nodes = g.hiddenCount();
  }

  PoleTask task_;
  int population_size_;
  NetworkOptions network_;
};

}  // namespace

void DoublePoleCart::push(double action) {
  const double force = (action - 0.5) * kForceMax * 2;
  for (int k = 0; k < 2; ++k) {
    const auto k1 = derivatives(s_, force);
    const auto k2 = derivatives(along(s_, k1, kStepS / 2), force);
    const auto k3 = derivatives(along(s_, k2, kStepS / 2), force);
    const auto k4 = derivatives(along(s_, k3, kStepS), force);
    for (std::size_t i = 0; i < s_.size(); ++i) {
      s_[i] += kStepS / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
  }
}

bool DoublePoleCart::failed() const {
  return std::abs(s_[0]) > kTrackHalfM || std::abs(s_[2]) > kFallRad || std::abs(s_[4]) > kFallRad;
}

CartState standardStart() {
  return {0, 0, 0.07, 0, 0, 0};
}

NeatParams poleParams(PoleTask task) {
  NeatParams p;
  p.outputs = 1;
  if (task == PoleTask::WithVelocities) {
    p.population_size = 150;
    p.inputs = 6;
  } else {
    p.population_size = 1000;
    p.inputs = 3;
    p.recurrent = true;  // the speeds have to be remembered
  }
  return p;
}

int balanceSteps(const Genome& g, PoleTask task, const CartState& start, int max_steps,
                 NetworkOptions network) {
  return fly(g, task, start, max_steps, network, [](const CartState&) {});
}

double gruauFitness(const Genome& g, NetworkOptions network) {
  std::array<double, kJiggleSteps> jiggle{};
  int step = 0;
  const int steps = fly(g, PoleTask::WithoutVelocities, standardStart(), kGruauSteps, network,
                        [&](const CartState& s) {
                          jiggle[static_cast<std::size_t>(step++ % kJiggleSteps)] =
                              std::abs(s[0]) + std::abs(s[1]) + std::abs(s[2]) + std::abs(s[3]);
                        });
  const double f1 = static_cast<double>(steps) / kGruauSteps;
  double sum = 0;
  for (const double j : jiggle) sum += j;
  const double f2 = steps < kJiggleSteps || sum <= 0 ? 0.0 : 0.75 / sum;
  return 0.1 * f1 + 0.9 * f2;
}

int generalisationScore(const Genome& g, PoleTask task, NetworkOptions network) {
  static constexpr std::array<double, 5> kAt{0.05, 0.25, 0.5, 0.75, 0.95};
  int passed = 0;
  for (const double a : kAt) {
    for (const double b : kAt) {
      for (const double c : kAt) {
        for (const double d : kAt) {
          const CartState start{a * 4.32 - 2.16,
                                b * 2.70 - 1.35,
                                c * 0.12566304 - 0.06283152,
                                d * 0.30019504 - 0.15009752,
                                0,
                                0};
          passed +=
              balanceSteps(g, task, start, kGeneralisationSteps, network) >= kGeneralisationSteps;
        }
      }
    }
  }
  return passed;
}

PoleRun runDoublePole(PoleTask task, const NeatParams& params, std::uint64_t seed,
                      int max_generations, NetworkOptions network) {
  Population pop(params, seed);
  PoleEvaluator poles(task, params.population_size, network);
  evolveUntilSolved(pop, poles, max_generations, [&] { return poles.run.solved; });
  if (poles.run.solved) return poles.run;
  PoleRun run;
  run.generations = max_generations;
  run.evaluations = static_cast<std::int64_t>(params.population_size) * max_generations;
  return run;
}

}  // namespace neat
