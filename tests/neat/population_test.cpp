#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#include "neatpilot/neat/genome_json.hpp"
#include "neatpilot/neat/operators.hpp"
#include "neatpilot/neat/population.hpp"

namespace {

neat::NeatParams params(int size) {
  neat::NeatParams p;
  p.population_size = size;
  p.inputs = 3;
  p.outputs = 2;
  return p;
}

// a made-up fitness with structure: rewards some weights and hidden nodes
double score(const neat::Genome& g) {
  double f = 1.0 + g.hiddenCount();
  for (const auto& c : g.connections) f += c.enabled ? std::max(0.0, c.weight) : 0.0;
  return f;
}

void evaluate(neat::Population& pop) {
  for (auto& g : pop.genomes()) {
    g.fitness = score(g);
    g.evaluated = true;
  }
}

// `n` generations: each scored by `score_all`, speciated and reproduced
void runGenerations(neat::Population& pop, int n, void (*score_all)(neat::Population&)) {
  for (int gen = 0; gen < n; ++gen) {
    score_all(pop);
    pop.speciate();
    pop.reproduce();
  }
}

// `before` generations, a checkpoint through JSON text, then `after` more of the original and of
// the restored copy: both end the same (each has its own random stream, so one after the other
// equals side by side)
void expectCheckpointContinuesIdentically(const neat::NeatParams& p, std::uint64_t seed, int before,
                                          int after, void (*score_all)(neat::Population&)) {
  neat::Population a(p, seed);
  runGenerations(a, before, score_all);
  const auto text = neat::populationToJson(a.save()).dump();
  neat::Population b(p, neat::populationFromJson(nlohmann::json::parse(text), "checkpoint"));
  runGenerations(a, after, score_all);
  runGenerations(b, after, score_all);
  EXPECT_EQ(neat::populationToJson(a.save()).dump(), neat::populationToJson(b.save()).dump());
}

TEST(Population, KeepsItsSizeAndUniqueIdsOverGenerations) {
  neat::Population pop(params(40), 1);
  std::set<std::int64_t> ids;
  for (int gen = 0; gen < 30; ++gen) {
    ASSERT_EQ(pop.genomes().size(), 40u);
    for (const auto& g : pop.genomes()) {
      EXPECT_TRUE(ids.insert(g.id).second) << "genome id reused: " << g.id;
      neat::checkGenome(g);
      EXPECT_FALSE(neat::hasCycle(g));
    }
    evaluate(pop);
    const auto st = pop.speciate();
    EXPECT_GE(st.species, 1);
    pop.reproduce();
  }
  EXPECT_EQ(pop.generation(), 30);
}

TEST(Population, SpeciatesByTheThreshold) {
  auto p = params(20);
  // half the genomes get very different weights: two species at threshold 3 with c3 = 0.4
  neat::Population pop(p, 2);
  auto& gs = pop.genomes();
  for (std::size_t i = 0; i < gs.size(); ++i) {
    for (auto& c : gs[i].connections) c.weight = i % 2 ? 8.0 : -8.0;
    gs[i].fitness = 1;
  }
  const auto st = pop.speciate();
  EXPECT_EQ(st.species, 2);
  for (const auto& s : pop.species()) EXPECT_EQ(s.members.size(), 10u);
}

TEST(Population, OffspringFollowSharedFitness) {
  auto p = params(30);
  p.elitism_min_species_size = 1000;  // no elites: the counts are only the shares
  p.mutate_only_prob = 1.0;
  p.add_node_prob = 0;
  p.add_connection_prob = 0;
  p.weight_mutate_prob = 0;
  neat::Population pop(p, 3);
  auto& gs = pop.genomes();
  // species A: 20 members of fitness 1 (shared sum 1); B: 10 members of fitness 2 (sum 2)
  for (std::size_t i = 0; i < gs.size(); ++i) {
    const bool b = i >= 20;
    for (auto& c : gs[i].connections) c.weight = b ? 8.0 : -8.0;
    gs[i].fitness = b ? 2.0 : 1.0;
  }
  pop.speciate();
  pop.reproduce();
  int in_b = 0;
  for (const auto& g : pop.genomes()) in_b += g.connections[0].weight > 0;
  EXPECT_EQ(in_b, 20);  // 2 / (1 + 2) of 30
}

TEST(Population, StagnantSpeciesDieUnlessProtected) {
  auto p = params(30);
  p.stagnation_generations = 3;
  p.protected_species = 1;
  p.add_node_prob = p.add_connection_prob = 0;
  p.weight_mutate_prob = 0;
  p.interspecies_mate_prob = 0;
  neat::Population pop(p, 4);
  for (int gen = 0; gen < 8; ++gen) {
    for (auto& g : pop.genomes()) {
      if (gen == 0) {
        const bool b = g.id % 2;
        for (auto& c : g.connections) c.weight = b ? 8.0 : -8.0;
      }
      // neither species ever improves; the one with weight +8 is better
      g.fitness = g.connections[0].weight > 0 ? 2.0 : 1.0;
    }
    const auto st = pop.speciate();
    if (gen >= 5) {
      EXPECT_EQ(st.species, 1) << "generation " << gen;
    }
    pop.reproduce();
  }
  for (const auto& g : pop.genomes()) EXPECT_GT(g.connections[0].weight, 0);
}

TEST(Population, ChampionSurvivesUnchanged) {
  neat::Population pop(params(40), 5);
  for (int gen = 0; gen < 10; ++gen) {
    evaluate(pop);
    pop.speciate();
    const auto best = *std::max_element(
        pop.genomes().begin(), pop.genomes().end(),
        [](const neat::Genome& a, const neat::Genome& b) { return a.fitness < b.fitness; });
    pop.reproduce();
    const bool kept = std::any_of(pop.genomes().begin(), pop.genomes().end(), [&](const auto& g) {
      return g.connections.size() == best.connections.size() &&
             std::equal(g.connections.begin(), g.connections.end(), best.connections.begin(),
                        [](const auto& x, const auto& y) {
                          return x.innovation == y.innovation && x.weight == y.weight &&
                                 x.enabled == y.enabled;
                        });
    });
    EXPECT_TRUE(kept) << "generation " << gen;
  }
}

TEST(Population, DynamicThresholdSteersTowardsTheTarget) {
  auto p = params(40);
  p.target_species = 4;
  p.compatibility_threshold = 0.5;  // far too low: many species at first
  neat::Population pop(p, 6);
  int last = 0;
  for (int gen = 0; gen < 40; ++gen) {
    evaluate(pop);
    last = pop.speciate().species;
    pop.reproduce();
  }
  EXPECT_GT(pop.threshold(), 0.5);
  EXPECT_LE(std::abs(last - 4), 3);
}

TEST(Population, SavedAndRestoredContinuesIdentically) {
  auto p = params(30);
  p.add_node_prob = 0.2;
  p.add_connection_prob = 0.3;
  expectCheckpointContinuesIdentically(p, 7, 5, 5, evaluate);
}

TEST(Population, SameSeedSameRunOtherSeedOtherRun) {
  auto run = [](std::uint64_t seed) {
    neat::Population pop(params(20), seed);
    runGenerations(pop, 5, evaluate);
    return neat::populationToJson(pop.save()).dump();
  };
  EXPECT_EQ(run(1), run(1));
  EXPECT_NE(run(1), run(2));
}

// A task whose fitness is zero for most genomes: nine in ten score nothing, the rest by a coin
// that does not look at the genome, so nearly every mating is a tie. With the reference
// implementation's tie rule the population's mean complexity stays within 3x of its start
// over 200 generations; with the other rule it grows past that.
double meanComplexityAfterTiedRun(bool ties_prefer_smaller) {
  auto p = params(150);
  p.ties_prefer_smaller = ties_prefer_smaller;
  neat::Population pop(p, 11);
  neat::Rng luck(5);
  double start = 0;
  for (const auto& g : pop.genomes()) start += g.complexity();
  start /= static_cast<double>(pop.genomes().size());
  double mean = 0;
  for (int gen = 0; gen < 200; ++gen) {
    for (auto& g : pop.genomes()) {
      g.fitness = luck.chance(0.1) ? 1.0 : 0.0;
      g.evaluated = true;
    }
    mean = pop.speciate().mean_complexity;
    pop.reproduce();
  }
  return mean / start;
}

TEST(Population, TiedFitnessKeepsComplexityBoundedWhenTiesPreferTheSmaller) {
  const double smaller = meanComplexityAfterTiedRun(true);
  const double both = meanComplexityAfterTiedRun(false);
  EXPECT_LT(smaller, 3.0);
  EXPECT_GT(both, 3.0);
  RecordProperty("growth_ties_prefer_smaller", std::to_string(smaller));
  RecordProperty("growth_ties_take_both", std::to_string(both));
}

// The NEAT paper's population-wide rule: once the best genome has not improved for
// population_stagnation_generations, only the two best species reproduce. Fitness here never
// improves after the first generation, and a tiny threshold keeps many species.
neat::NeatParams manySpecies(int stalled) {
  auto p = params(60);
  p.compatibility_threshold = 0.05;
  p.target_species = 0;
  p.weight_coefficient = 5.0;
  p.population_stagnation_generations = stalled;
  return p;
}

void scoreFlat(neat::Population& pop) {
  for (std::size_t i = 0; i < pop.genomes().size(); ++i) {
    pop.genomes()[i].fitness = 1.0 + static_cast<double>(i % 7);  // the same best every time
    pop.genomes()[i].evaluated = true;
  }
}

TEST(Population, AStalledPopulationBreedsFromItsTwoBestSpeciesOnly) {
  for (const int stalled : {0, 3}) {
    neat::Population pop(manySpecies(stalled), 4);
    std::vector<std::size_t> after;  // species left with offspring after each generation
    for (int gen = 0; gen < 5; ++gen) {
      scoreFlat(pop);
      const auto st = pop.speciate();
      ASSERT_GT(st.species, 4) << "the test needs many species";
      pop.reproduce();
      after.push_back(pop.species().size());
    }
    if (stalled == 0) {
      EXPECT_GT(after[3], 2u);  // today's rules alone: stagnation at 15 generations
    } else {
      EXPECT_GT(after[2], 2u);  // generations 0-2: not yet stalled for 3
      EXPECT_EQ(after[3], 2u);  // generation 3: stalled since 0, two species breed
      EXPECT_GT(after[4], 2u);  // and its clock restarted
    }
  }
}

TEST(Population, TheStallClockSurvivesACheckpoint) {
  expectCheckpointContinuesIdentically(manySpecies(3), 4, 2, 4, scoreFlat);
}

}  // namespace
