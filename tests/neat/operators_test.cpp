#include <gtest/gtest.h>

#include <set>

#include "neatpilot/neat/operators.hpp"
#include "test_genomes.hpp"

namespace {

using neat_test::addHidden;
using neat_test::bare;
using neat_test::connect;

neat::NeatParams params() {
  neat::NeatParams p;
  p.inputs = 2;
  p.outputs = 1;
  return p;
}

TEST(Distance, ExcessDisjointAndWeightTermsByHand) {
  // a: innovations 1 2 3 4 5 ; b: 1 2 4 6 7 8 (the NEAT paper's figure-4 pattern)
  auto a = bare(2, 1), b = bare(2, 1);
  connect(a, 1, 0, 3, 1.0);
  connect(a, 2, 1, 3, 0.5);
  connect(a, 3, 2, 3, 0.0);
  connect(a, 4, 0, 4, 1.0);
  connect(a, 5, 1, 4, 1.0);
  connect(b, 1, 0, 3, 0.0);
  connect(b, 2, 1, 3, 0.5);
  connect(b, 4, 0, 4, 3.0);
  connect(b, 6, 2, 4, 1.0);
  connect(b, 7, 0, 5, 1.0);
  connect(b, 8, 1, 5, 1.0);
  auto p = params();
  // matching 1 2 4: |1-0| + 0 + |1-3| = 3, mean 1; disjoint 3 5 (inside b's range);
  // excess 6 7 8 (beyond a's highest innovation, 5); fewer than 20 genes: N = 1
  EXPECT_DOUBLE_EQ(neat::compatibilityDistance(a, b, p), 1.0 * 3 + 1.0 * 2 + 0.4 * 1.0);
  EXPECT_DOUBLE_EQ(neat::compatibilityDistance(b, a, p), 1.0 * 3 + 1.0 * 2 + 0.4 * 1.0);
  p.excess_coefficient = 2.0;
  p.disjoint_coefficient = 0.5;
  p.weight_coefficient = 3.0;
  EXPECT_DOUBLE_EQ(neat::compatibilityDistance(a, b, p), 2.0 * 3 + 0.5 * 2 + 3.0 * 1.0);
  // with N normalisation: larger genome has 6 genes
  p.normalise_below_genes = 1;
  EXPECT_DOUBLE_EQ(neat::compatibilityDistance(a, b, p), (2.0 * 3 + 0.5 * 2) / 6 + 3.0 * 1.0);
  EXPECT_DOUBLE_EQ(neat::compatibilityDistance(a, a, p), 0.0);
}

TEST(Innovation, SameMutationInOneGenerationSharesNumbers) {
  neat::InnovationTracker t(10, 5);
  EXPECT_EQ(t.connection(0, 3), 10);
  EXPECT_EQ(t.connection(1, 3), 11);
  EXPECT_EQ(t.connection(0, 3), 10);
  const auto s1 = t.split(4, 0, 3);
  const auto s2 = t.split(4, 0, 3);
  EXPECT_EQ(s1.node, 5);
  EXPECT_EQ(s1.node, s2.node);
  EXPECT_EQ(s1.in_innovation, s2.in_innovation);
  EXPECT_EQ(s1.out_innovation, s2.out_innovation);
  EXPECT_EQ(t.split(7, 1, 3).node, 6);
  t.newGeneration();
  // a new generation: the same mutation is a new innovation, counters never go back
  const auto again = t.connection(0, 3);
  EXPECT_EQ(again, 16);
  EXPECT_EQ(t.connection(0, 3), again);
  EXPECT_EQ(t.split(4, 0, 3).node, 7);
}

TEST(Mutation, AddNodeInTwoGenomesOfOneGenerationMatches) {
  auto p = params();
  neat::Rng rng(3);
  auto a = neat::initialGenome(p, 0, rng);
  // only one enabled connection, so both genomes must split it
  for (std::size_t i = 1; i < a.connections.size(); ++i) a.connections[i].enabled = false;
  auto b = a;
  b.id = 1;
  neat::InnovationTracker t(neat::initialInnovationCount(p), neat::initialNodeCount(p));
  ASSERT_TRUE(neat::mutateAddNode(a, p, t, rng));
  ASSERT_TRUE(neat::mutateAddNode(b, p, t, rng));
  ASSERT_EQ(a.nodes.size(), 5u);
  EXPECT_EQ(a.nodes.back().id, b.nodes.back().id);
  ASSERT_EQ(a.connections.size(), b.connections.size());
  for (std::size_t i = 0; i < a.connections.size(); ++i) {
    EXPECT_EQ(a.connections[i].innovation, b.connections[i].innovation);
  }
  // the split connection is disabled; the new path: in-weight 1, out-weight the old weight
  EXPECT_FALSE(a.connections[0].enabled);
  const auto& in = a.connections[a.connections.size() - 2];
  const auto& out = a.connections.back();
  EXPECT_EQ(in.from, a.connections[0].from);
  EXPECT_EQ(in.to, a.nodes.back().id);
  EXPECT_DOUBLE_EQ(in.weight, 1.0);
  EXPECT_EQ(out.to, a.connections[0].to);
  EXPECT_DOUBLE_EQ(out.weight, a.connections[0].weight);
  neat::checkGenome(a);
}

TEST(Mutation, AddConnectionNeverClosesACycleInFeedForwardRuns) {
  auto p = params();
  p.add_connection_tries = 50;
  neat::Rng rng(11);
  neat::InnovationTracker t(100, 10);
  for (int trial = 0; trial < 200; ++trial) {
    auto g = bare(2, 1);
    addHidden(g, 4);
    addHidden(g, 5);
    connect(g, 1, 0, 4, 1);
    connect(g, 2, 4, 5, 1);
    connect(g, 3, 5, 3, 1);
    for (int k = 0; k < 6; ++k) neat::mutateAddConnection(g, p, t, rng);
    EXPECT_FALSE(neat::hasCycle(g)) << "trial " << trial;
    neat::checkGenome(g);
  }
  p.recurrent = true;
  bool cycle_seen = false;
  for (int trial = 0; trial < 200 && !cycle_seen; ++trial) {
    auto g = bare(2, 1);
    addHidden(g, 4);
    connect(g, 1, 0, 4, 1);
    connect(g, 2, 4, 3, 1);
    for (int k = 0; k < 6; ++k) neat::mutateAddConnection(g, p, t, rng);
    cycle_seen = neat::hasCycle(g);
  }
  EXPECT_TRUE(cycle_seen) << "recurrent runs may close cycles";
}

TEST(Mutation, WeightsPerturbOrReplaceWithinBounds) {
  auto p = params();
  p.weight_max = 3.0;
  p.weight_perturb_power = 5.0;
  neat::Rng rng(5);
  auto g = neat::initialGenome(p, 0, rng);
  const auto before = g.connections;
  for (int i = 0; i < 100; ++i) neat::mutateWeights(g, p, rng);
  for (std::size_t i = 0; i < g.connections.size(); ++i) {
    EXPECT_LE(std::abs(g.connections[i].weight), 3.0);
    EXPECT_NE(g.connections[i].weight, before[i].weight);
  }
  // replacement only: every weight lands in the initial range
  p.weight_perturb_prob = 0.0;
  neat::mutateWeights(g, p, rng);
  for (const auto& c : g.connections) EXPECT_LE(std::abs(c.weight), p.weight_init_range);
}

TEST(Crossover, MatchingFromEitherDisjointAndExcessFromTheFitter) {
  auto a = bare(2, 1), b = bare(2, 1);
  addHidden(a, 4);
  addHidden(b, 4);
  addHidden(b, 5);
  connect(a, 1, 0, 3, 1.0);
  connect(a, 2, 1, 3, 1.0);
  connect(a, 3, 0, 4, 1.0);
  connect(a, 4, 4, 3, 1.0);
  connect(b, 1, 0, 3, -1.0);
  connect(b, 2, 1, 3, -1.0);
  connect(b, 5, 1, 5, -1.0);
  connect(b, 6, 5, 3, -1.0);
  a.fitness = 2;
  b.fitness = 1;
  auto p = params();
  neat::Rng rng(1);
  int from_b = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const auto c = neat::crossover(a, b, p, 9, rng);
    ASSERT_EQ(c.connections.size(), 4u);  // a's genes only: 1 2 3 4
    EXPECT_EQ(c.connections[2].innovation, 3);
    EXPECT_EQ(c.connections[3].innovation, 4);
    EXPECT_DOUBLE_EQ(c.connections[2].weight, 1.0);
    from_b += c.connections[0].weight < 0;
    EXPECT_EQ(c.nodes.size(), a.nodes.size());
    EXPECT_EQ(c.id, 9);
  }
  EXPECT_NEAR(from_b / 400.0, 0.5, 0.08);
  // the argument order does not matter: fitness decides
  const auto c = neat::crossover(b, a, p, 9, rng);
  EXPECT_EQ(c.connections.size(), 4u);
}

// with ties_prefer_smaller off (the default is on), parents of equal fitness both pass on their
// unmatched genes
TEST(Crossover, EqualFitnessWithoutTiesPreferSmallerTakesUnmatchedGenesFromBoth) {
  auto a = bare(2, 1), b = bare(2, 1);
  connect(a, 1, 0, 3, 1.0);
  connect(a, 2, 1, 3, 1.0);
  connect(b, 1, 0, 3, 1.0);
  connect(b, 5, 2, 3, 1.0);
  a.fitness = b.fitness = 1;
  auto p = params();
  p.ties_prefer_smaller = false;
  neat::Rng rng(2);
  int with5 = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const auto c = neat::crossover(a, b, p, 0, rng);
    for (const auto& g : c.connections) with5 += g.innovation == 5;
  }
  EXPECT_GT(with5, 100);
  EXPECT_LT(with5, 300);
}

// NEAT's reference implementation: of parents with equal fitness the smaller counts as the
// fitter, so the child has exactly its genes, whichever parent comes first
TEST(Crossover, EqualFitnessWithTiesPreferSmallerTakesTheSmallerParentsGenes) {
  auto big = bare(2, 1), small = bare(2, 1);
  addHidden(big, 4);
  connect(big, 1, 0, 3, 1.0);
  connect(big, 2, 1, 3, 1.0);
  connect(big, 3, 0, 4, 1.0);
  connect(big, 4, 4, 3, 1.0);
  connect(small, 1, 0, 3, -1.0);
  connect(small, 5, 2, 3, -1.0);
  big.fitness = small.fitness = 1;
  auto p = params();
  p.ties_prefer_smaller = true;
  neat::Rng rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    for (const bool big_first : {true, false}) {
      const auto c = big_first ? neat::crossover(big, small, p, 0, rng)
                               : neat::crossover(small, big, p, 0, rng);
      ASSERT_EQ(c.connections.size(), 2u);
      EXPECT_EQ(c.connections[0].innovation, 1);
      EXPECT_EQ(c.connections[1].innovation, 5);
      EXPECT_EQ(c.nodes.size(), small.nodes.size());
    }
  }
}

TEST(Crossover, DisabledInEitherParentIsDisabledThreeQuartersOfTheTime) {
  auto a = bare(2, 1), b = bare(2, 1);
  connect(a, 1, 0, 3, 1.0, false);
  connect(b, 1, 0, 3, 1.0, true);
  connect(a, 2, 1, 3, 1.0, true);
  connect(b, 2, 1, 3, 1.0, true);
  a.fitness = 2;
  b.fitness = 1;
  auto p = params();
  neat::Rng rng(7);
  int disabled = 0, other_disabled = 0;
  const int n = 20000;
  for (int trial = 0; trial < n; ++trial) {
    const auto c = neat::crossover(a, b, p, 0, rng);
    disabled += !c.connections[0].enabled;
    other_disabled += !c.connections[1].enabled;
  }
  // decided once: 0.75, not 0.75 + 0.25 * 0.5 = 0.875 (re-rolling after inheritance)
  EXPECT_NEAR(disabled / double(n), 0.75, 0.015);
  EXPECT_EQ(other_disabled, 0);
}

TEST(Crossover, FeedForwardChildNeverHasACycle) {
  // the fitter parent disabled 3->4 and then grew 4->3; re-enabling 3->4 would close a cycle
  auto a = bare(1, 1), b = bare(1, 1);
  addHidden(a, 3);
  addHidden(b, 3);
  connect(a, 1, 0, 2, 1.0);
  connect(a, 2, 2, 3, 1.0, false);
  connect(a, 3, 3, 2, 1.0);
  connect(a, 4, 0, 3, 1.0);
  connect(b, 1, 0, 2, 1.0);
  connect(b, 2, 2, 3, 1.0);
  connect(b, 4, 0, 3, 1.0);
  a.fitness = 2;
  b.fitness = 1;
  auto p = params();
  p.inputs = 1;
  neat::Rng rng(4);
  for (int trial = 0; trial < 500; ++trial) {
    const auto c = neat::crossover(a, b, p, 0, rng);
    EXPECT_FALSE(neat::hasCycle(c));
  }
}

TEST(Initial, EveryInitialGenomeSharesItsInnovations) {
  auto p = params();
  neat::Rng rng(1);
  const auto a = neat::initialGenome(p, 0, rng);
  const auto b = neat::initialGenome(p, 1, rng);
  ASSERT_EQ(a.connections.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(a.connections[i].innovation, b.connections[i].innovation);
    EXPECT_EQ(a.connections[i].to, 3);
  }
  EXPECT_NE(a.connections[0].weight, b.connections[0].weight);
  EXPECT_EQ(a.complexity(), 4 + 3);
  neat::checkGenome(a);
}

}  // namespace
