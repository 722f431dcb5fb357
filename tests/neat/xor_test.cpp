#include <gtest/gtest.h>

#include "neatpilot/neat/operators.hpp"
#include "neatpilot/neat/xor_experiment.hpp"

namespace {

TEST(Xor, FitnessAndSuccessByHand) {
  // a hand-made XOR net: hidden = AND-ish, output = OR minus AND
  auto p = neat::xorParams();
  neat::Rng rng(1);
  auto g = neat::initialGenome(p, 0, rng);
  g.nodes.push_back({4, neat::NodeKind::Hidden, neat::Activation::SteepenedSigmoid});
  g.connections = {{0, 0, 3, 2.0, true}, {1, 1, 3, 2.0, true}, {2, 2, 3, -1.0, true},
                   {3, 0, 4, 2.0, true}, {4, 1, 4, 2.0, true}, {5, 2, 4, -3.0, true},
                   {6, 4, 3, -4.0, true}};
  bool solved = false;
  const double f = neat::xorFitness(g, solved);
  EXPECT_TRUE(solved);
  EXPECT_GT(f, 9.0);
  EXPECT_LE(f, 16.0);
  g.connections[6].weight = 0;  // OR, not XOR: (1,1) is wrong
  neat::xorFitness(g, solved);
  EXPECT_FALSE(solved);
}

// The NEAT paper's XOR experiment on 50 seeds: every run solves it, with fewer evaluations
// than the acceptable band of shared/reference/neat.md (the paper's mean is 4,755; bench
// reports ours). Deterministic: the same seeds give the same counts on every machine.
TEST(Xor, SolvesEverySeed) {
  std::vector<neat::XorRun> runs;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    runs.push_back(neat::runXor(neat::xorParams(), seed, 200));
  }
  const auto s = neat::summariseXor(runs);
  EXPECT_EQ(s.failures, 0);
  EXPECT_LT(s.mean_evaluations, 10000);
  EXPECT_GE(s.mean_hidden, 1.0);  // XOR needs a hidden node
  EXPECT_EQ(neat::runXor(neat::xorParams(), 3, 200).evaluations, runs[2].evaluations);
}

}  // namespace
