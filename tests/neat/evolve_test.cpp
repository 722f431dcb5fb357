#include "neatpilot/neat/evolve.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace {

neat::NeatParams small() {
  neat::NeatParams p;
  p.population_size = 20;
  p.inputs = 2;
  p.outputs = 1;
  return p;
}

// scores by genome size, so the run has something to select; can leave one genome out
class SizeTask final : public neat::Evaluator {
 public:
  bool evaluate(std::span<neat::Genome> genomes, int generation) override {
    seen.push_back(generation);
    for (std::size_t i = 0; i < genomes.size(); ++i) {
      if (skip_one && i == 3) continue;
      genomes[i].fitness = 1.0 + genomes[i].complexity();
      genomes[i].evaluated = true;
    }
    return generation < stop_at;
  }
  std::vector<int> seen;
  bool skip_one = false;
  int stop_at = 1 << 30;
};

TEST(Evolve, RunsEveryGenerationUntilTheGoalWithCallbacksInOrder) {
  neat::Population pop(small(), 1);
  SizeTask task;
  std::vector<std::string> events;
  neat::EvolveCallbacks cb;
  cb.on_generation = [&](const neat::Population& p, const neat::GenerationStats& st) {
    EXPECT_EQ(st.generation, p.generation());
    EXPECT_GE(st.species, 1);
    events.push_back("scored " + std::to_string(p.generation()));
    return true;
  };
  cb.on_bred = [&](const neat::Population& p) {
    events.push_back("bred " + std::to_string(p.generation()));
  };
  const auto r = neat::evolve(pop, task, 3, cb);
  EXPECT_EQ(r.generations, 3);
  EXPECT_FALSE(r.stopped);
  EXPECT_EQ(task.seen, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(events, (std::vector<std::string>{"scored 0", "bred 1", "scored 1", "bred 2",
                                              "scored 2", "bred 3"}));
  // it continues from where the population stands
  EXPECT_EQ(neat::evolve(pop, task, 5).generations, 5);
}

TEST(Evolve, AGenomeLeftWithoutFitnessIsAnError) {
  neat::Population pop(small(), 1);
  SizeTask task;
  task.skip_one = true;
  try {
    neat::evolve(pop, task, 2);
    FAIL() << "no error";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("was not evaluated"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("genome " + std::to_string(pop.genomes()[3].id)),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(pop.generation(), 0);  // nothing was bred from a half-scored generation
}

TEST(Evolve, TheEvaluatorOrACallbackStopsTheRun) {
  neat::Population pop(small(), 1);
  SizeTask task;
  task.stop_at = 1;  // generation 1 is evaluated, then the evaluator says stop
  auto r = neat::evolve(pop, task, 10);
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.generations, 1);
  neat::EvolveCallbacks cb;
  cb.on_generation = [](const neat::Population&, const neat::GenerationStats&) { return false; };
  task.stop_at = 1 << 30;
  r = neat::evolve(pop, task, 10, cb);
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.generations, 1);  // scored but not bred
}

}  // namespace
