// Robust training's pieces as the trainer uses them: common random numbers within a generation,
// held-out validation seeds, the aggregates, and validation picking among the best.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <set>
#include <stdexcept>

#include "neatpilot/host/episode/episode_farm.hpp"
#include "neatpilot/host/episode/local_farm.hpp"
#include "neatpilot/host/training/generation_scoring.hpp"
#include "neatpilot/neat/population.hpp"

namespace {

host::TrainingSetup smallSetup(std::vector<std::string> extra = {}) {
  std::vector<std::string> overrides{"neat.population_size=6",  "neat.weight_init_range=0.05",
                                     "scenario.duration_s=3",   "scenario.start_z_m=1.5",
                                     "train.trials=2",          "train.end_on_crash=false",
                                     "randomize.enabled=true",  "randomize.mass_fraction=0.05",
                                     "wind.gust_sigma_mps=0.5", "pilot.extra_inputs=target_body"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return host::trainingSetupFrom(host::Config::load({}, overrides), "loopback");
}

TEST(RobustTraining, TheSameNetworkScoresTheSameWithinAGeneration) {
  const auto setup = smallSetup();
  neat::Population pop(setup.neat, 3);
  std::vector<neat::Genome> genomes = pop.genomes();
  auto twin = genomes[0];
  twin.id = 999;  // another genome id: the episodes must not depend on it
  genomes.push_back(twin);
  host::LocalFarm one(setup, 1);
  const auto a = host::scoreGeneration(one, setup, genomes, 4, nullptr);
  ASSERT_FALSE(a.interrupted);
  EXPECT_EQ(a.fitness.front(), a.fitness.back());
  EXPECT_NE(a.fitness[0], a.fitness[1]) << "different networks scored alike: nothing was tested";
  EXPECT_EQ(a.episodes, static_cast<std::int64_t>(genomes.size()) * 2);
  // another generation meets other episodes
  const auto b = host::scoreGeneration(one, setup, genomes, 5, nullptr);
  EXPECT_NE(a.fitness[0], b.fitness[0]);
  // and the number of workers changes nothing
  host::LocalFarm two(setup, 2);
  EXPECT_EQ(host::scoreGeneration(two, setup, genomes, 4, nullptr).fitness, a.fitness);
}

// a farm that scores without flying: fitness from the genome's index and the episode's seed
class ScriptedFarm final : public host::EpisodeFarm {
 public:
  std::vector<std::vector<host::EpisodeJob>> batches;
  std::vector<host::EpisodeScore> fly(std::span<const neat::Genome>,
                                      std::span<const host::EpisodeJob> jobs,
                                      const std::atomic<bool>*) override {
    batches.emplace_back(jobs.begin(), jobs.end());
    std::vector<host::EpisodeScore> out;
    for (const auto& j : jobs) {
      host::EpisodeScore e;
      e.flown = true;
      e.completed = true;
      e.fitness = static_cast<double>((j.genome * 7919u + j.seed % 1000u) % 1000u);
      out.push_back(e);
    }
    return out;
  }
};

TEST(StagedEvaluation, OnlyTheBestOnTheFirstTrialFlyTheRest) {
  const auto setup = smallSetup({"train.trials=3", "train.staged_keep=0.5",
                                 "train.validation_top=2", "neat.population_size=8"});
  neat::Population pop(setup.neat, 3);
  const auto& genomes = pop.genomes();
  ASSERT_EQ(genomes.size(), 8u);
  ScriptedFarm farm;
  const auto r = host::scoreGeneration(farm, setup, genomes, 2, nullptr);
  ASSERT_EQ(farm.batches.size(), 2u);
  ASSERT_EQ(farm.batches[0].size(), 8u);  // every genome, the first trial
  ASSERT_EQ(farm.batches[1].size(), 8u);  // four genomes, the other two trials
  EXPECT_EQ(r.episodes, 16);
  const auto first = host::trainingEpisodeSeed(setup.seed, 2, 0);
  std::vector<double> first_fitness(8);
  for (const auto& j : farm.batches[0]) {
    EXPECT_EQ(j.seed, first);
    first_fitness[j.genome] = static_cast<double>((j.genome * 7919u + j.seed % 1000u) % 1000u);
  }
  std::set<std::uint32_t> promoted;
  for (const auto& j : farm.batches[1]) {
    EXPECT_NE(j.seed, first);
    promoted.insert(j.genome);
  }
  ASSERT_EQ(promoted.size(), 4u);
  double lowest_promoted = 1e9;
  for (std::uint32_t g = 0; g < 8; ++g) {
    if (!promoted.count(g)) continue;
    lowest_promoted = std::min(lowest_promoted, r.fitness[g]);
    for (std::uint32_t o = 0; o < 8; ++o) {
      if (!promoted.count(o)) {
        EXPECT_GE(first_fitness[g], first_fitness[o]) << g << " " << o;
      }
    }
  }
  for (std::uint32_t g = 0; g < 8; ++g) {
    if (promoted.count(g)) continue;
    // judged on one episode, below every genome judged on three
    EXPECT_LE(r.fitness[g], lowest_promoted);
    EXPECT_LE(r.fitness[g], first_fitness[g]);
  }
  EXPECT_EQ(r.tally.completed, 8);
}

TEST(StagedEvaluation, KeepsAtLeastValidationsGenomesAndIsOffAtOne) {
  ScriptedFarm few;
  const auto keep_few =
      smallSetup({"train.trials=3", "train.staged_keep=0.1", "train.validation_episodes=2",
                  "train.validation_top=3", "neat.population_size=8"});
  neat::Population pop(keep_few.neat, 3);
  (void)host::scoreGeneration(few, keep_few, pop.genomes(), 0, nullptr);
  ASSERT_EQ(few.batches.size(), 2u);
  EXPECT_EQ(few.batches[1].size(), 6u);  // 3 genomes (not 1) x 2 trials
  ScriptedFarm all;
  const auto off = smallSetup({"train.trials=3", "neat.population_size=8"});
  const auto r = host::scoreGeneration(all, off, pop.genomes(), 0, nullptr);
  ASSERT_EQ(all.batches.size(), 1u);
  EXPECT_EQ(all.batches[0].size(), 24u);
  EXPECT_EQ(r.episodes, 24);
}

TEST(StagedEvaluation, FlownEpisodesGiveTheSameScoresOnAnyNumberOfWorkers) {
  const auto setup = smallSetup({"train.trials=3", "train.staged_keep=0.5"});
  neat::Population pop(setup.neat, 3);
  host::LocalFarm one(setup, 1), two(setup, 2);
  const auto a = host::scoreGeneration(one, setup, pop.genomes(), 1, nullptr);
  const auto b = host::scoreGeneration(two, setup, pop.genomes(), 1, nullptr);
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_EQ(a.episodes, 6 + 3 * 2);
}

TEST(Curriculum, EarlyGenerationsFlyShortEpisodesAndValidationTheFullLength) {
  const auto setup = smallSetup({"train.short_episode_s=1.5", "train.short_generations=2",
                                 "train.validation_episodes=2", "train.validation_top=2"});
  neat::Population pop(setup.neat, 3);
  auto genomes = pop.genomes();
  ScriptedFarm farm;
  for (int generation : {0, 1, 2}) {
    (void)host::scoreGeneration(farm, setup, genomes, generation, nullptr);
    for (const auto& j : farm.batches.back()) {
      EXPECT_EQ(j.duration_s, generation < 2 ? 1.5 : 0.0) << generation;
    }
  }
  (void)host::validateBest(farm, setup, genomes, host::validationEpisodeSeeds(setup), nullptr);
  for (const auto& j : farm.batches.back()) EXPECT_EQ(j.duration_s, 0.0);
  // and a job's length is the flight's: 1.5 s against scenario.duration_s = 3
  host::LocalFarm local(setup, 1);
  const auto seed = host::trainingEpisodeSeed(setup.seed, 0, 0);
  const auto short_flight = local.flyGenome(0, genomes[0], seed, nullptr, nullptr, 1.5);
  const auto full_flight = local.flyGenome(0, genomes[0], seed, nullptr, nullptr);
  EXPECT_NEAR(short_flight.session.flown_s, 1.5, 0.01);
  EXPECT_NEAR(full_flight.session.flown_s, 3.0, 0.01);
  // the same episode's start: the short flight's score is not the full one's
  EXPECT_NE(short_flight.fitness.total, full_flight.fitness.total);
}

TEST(RobustTraining, ValidationSeedsAreNeverTrainingSeeds) {
  std::set<std::uint64_t> training;
  for (int g = 0; g < 1000; ++g) {
    for (int t = 0; t < 10; ++t) training.insert(host::trainingEpisodeSeed(7, g, t));
  }
  EXPECT_EQ(training.size(), 10000u);
  for (int v = 0; v < 1000; ++v) {
    EXPECT_EQ(training.count(host::validationEpisodeSeed(7, v)), 0u) << v;
  }
  // small seeds are what evaluate and fly use by default: training never meets them either
  for (std::uint64_t s = 0; s < 100000; ++s) EXPECT_EQ(training.count(s), 0u);
  EXPECT_NE(host::validationEpisodeSeed(7, 0), host::validationEpisodeSeed(8, 0));
}

TEST(RobustTraining, Aggregates) {
  const std::vector<double> v{3, 1, 2, 10};
  EXPECT_DOUBLE_EQ(host::aggregateFitness(v, {host::Aggregate::Mean, 0}), 4.0);
  EXPECT_DOUBLE_EQ(host::aggregateFitness(v, {host::Aggregate::Min, 0}), 1.0);
  // sorted 1 2 3 10: the 0.25 quantile lies at position 0.75, between 1 and 2
  EXPECT_DOUBLE_EQ(host::aggregateFitness(v, {host::Aggregate::Quantile, 0.25}), 1.75);
  EXPECT_DOUBLE_EQ(host::aggregateFitness(v, {host::Aggregate::Quantile, 1.0}), 10.0);
  EXPECT_THROW(
      host::trainingSetupFrom(host::Config::load({}, {"train.aggregate=median"}), "loopback"),
      host::ConfigError);
}

TEST(RobustTraining, ValidationPicksAmongTheBestOnTraining) {
  const auto setup = smallSetup({"train.validation_episodes=3", "train.validation_top=2"});
  neat::Population pop(setup.neat, 3);
  auto genomes = pop.genomes();
  host::LocalFarm farm(setup, 2);
  const auto scores = host::scoreGeneration(farm, setup, genomes, 0, nullptr);
  for (std::size_t g = 0; g < genomes.size(); ++g) genomes[g].fitness = scores.fitness[g];
  const auto seeds = host::validationEpisodeSeeds(setup);
  ASSERT_EQ(seeds.size(), 3u);
  const auto v = host::validateBest(farm, setup, genomes, seeds, nullptr);
  ASSERT_TRUE(v.best.has_value());
  EXPECT_EQ(v.episodes, 6);
  EXPECT_EQ(v.score.episodes, 3);
  // the pick is one of the two best on training
  std::vector<double> sorted = scores.fitness;
  std::sort(sorted.rbegin(), sorted.rend());
  EXPECT_GE(genomes[*v.best].fitness, sorted[1]);
  // flown again, the pick scores the same there: validation episodes are fixed
  EXPECT_EQ(host::validateBest(farm, setup, genomes, seeds, nullptr).score.fitness,
            v.score.fitness);
}

// the farm's threads live across batches: every job runs once per batch, on every worker, and a
// job's exception ends its batch and reaches the caller without stopping the farm
TEST(LocalFarm, RunsEveryJobOnceBatchAfterBatchAndPassesOnAnError) {
  const auto setup = smallSetup();
  host::LocalFarm farm(setup, 3);
  ASSERT_EQ(farm.size(), 3u);
  for (int batch = 0; batch < 20; ++batch) {
    std::vector<std::atomic<int>> runs(200);
    farm.run(runs.size(), [&](std::size_t, std::size_t job) { ++runs[job]; });
    for (const auto& r : runs) {
      ASSERT_EQ(r.load(), 1) << "batch " << batch;
    }
  }
  // every worker takes part: each one's first job waits until all three are in one, so no
  // worker can take the others' share, however busy the machine (a minute's limit, not a race)
  std::mutex m;
  std::condition_variable all_in;
  std::set<std::size_t> workers;
  bool waited_too_long = false;
  farm.run(30, [&](std::size_t w, std::size_t) {
    std::unique_lock lock(m);
    if (!workers.insert(w).second) return;
    all_in.notify_all();
    if (!all_in.wait_for(lock, std::chrono::minutes(1), [&] { return workers.size() == 3; })) {
      waited_too_long = true;
    }
  });
  EXPECT_EQ(workers.size(), 3u);
  EXPECT_FALSE(waited_too_long);
  EXPECT_THROW(farm.run(50,
                        [](std::size_t, std::size_t job) {
                          if (job == 7) throw std::runtime_error("job 7");
                        }),
               std::runtime_error);
  std::atomic<int> after{0};
  farm.run(10, [&](std::size_t, std::size_t) { ++after; });
  EXPECT_EQ(after.load(), 10);
  farm.run(0, [](std::size_t, std::size_t) { FAIL() << "no jobs, no calls"; });
}

}  // namespace
