#include "neatpilot/host/training/trainer.hpp"

#include <chrono>
#include <filesystem>
#include <memory>
#include <utility>

#include "neatpilot/host/config/settings_history.hpp"
#include "neatpilot/host/training/reflight.hpp"
#include "neatpilot/host/training/training_run.hpp"
#include "neatpilot/neat/evolve.hpp"

namespace host {
namespace {

namespace fs = std::filesystem;
using clock_type = std::chrono::steady_clock;

// score: one generation's episodes on the farm, the task neat::evolve() runs
class EpisodeEvaluator final : public neat::Evaluator {
 public:
  EpisodeEvaluator(EpisodeFarm& farm, const TrainingSetup& setup, const std::atomic<bool>* stop)
      : farm_(farm), setup_(setup), stop_(stop) {}
  bool evaluate(std::span<neat::Genome> genomes, int generation) override {
    started = clock_type::now();
    scores = scoreGeneration(farm_, setup_, genomes, generation, stop_);
    if (scores.interrupted) return false;
    for (std::size_t g = 0; g < genomes.size(); ++g) {
      genomes[g].fitness = scores.fitness[g];
      genomes[g].evaluated = true;
    }
    return true;
  }
  GenerationScores scores;
  clock_type::time_point started;

 private:
  EpisodeFarm& farm_;
  const TrainingSetup& setup_;
  const std::atomic<bool>* stop_;
};

// Where a run's episodes fly: its own workers, or the farm made around them (MPI), for
// training and validation; in a hybrid run the bench for re-flights, with the set-up its
// workers need for as long as they live.
struct RunFarms {
  RunFarms(const TrainingRun& run, LocalFarm& local)
      : made(run.options.make_farm ? run.options.make_farm(local, run.config_ini) : nullptr),
        farm(made ? made.get() : &local),
        reflight_setup(withFcs(run.setup, run.setup.reflight_fcs)) {
    if (!run.hybrid()) return;
    reflight_farm = std::make_unique<LocalFarm>(reflight_setup, workersFor(reflight_setup, 1));
  }
  std::unique_ptr<EpisodeFarm> made;
  EpisodeFarm* farm;
  const TrainingSetup reflight_setup;
  std::unique_ptr<LocalFarm> reflight_farm;
};

// After a generation was scored: validate, re-fly, crown, record. False stops the run.
bool finishGeneration(TrainingRun& run, RunFarms& farms, const EpisodeEvaluator& episodes,
                      GenerationEta& eta, const neat::Population& population,
                      const neat::GenerationStats& stats, TrainResult& result) {
  const int gen = population.generation();  // from 0 here; files and the console count from 1
  const auto& genomes = population.genomes();
  const auto* stop = run.options.stop;
  run.evaluations += episodes.scores.episodes;
  const auto validated = validateBest(*farms.farm, run.setup, genomes, run.validation_seeds, stop);
  if (validated.interrupted) {
    result.interrupted = true;
    return false;
  }
  run.evaluations += validated.episodes;
  GenerationReport r;
  if (run.hybrid() && (gen + 1) % run.setup.episodes.reflight_every == 0) {
    auto reflown = reflyBest(*farms.reflight_farm, run.setup, genomes, gen, stop);
    if (reflown.interrupted) {
      result.interrupted = true;
      return false;
    }
    r.reflights = std::move(reflown.rows);
  }
  crownChampion(run, genomes, gen, validated, stats.best_index, r.reflights);
  r.stats = stats;
  r.generations_total = run.total_generations;
  r.tally = episodes.scores.tally;
  r.evaluations = run.evaluations;
  r.champion_fitness = run.champion.pilot.genome.fitness;
  r.champion_validation = run.champion.pilot.validation;
  r.validation_best = validated.score;
  r.wall_s = std::chrono::duration<double>(clock_type::now() - episodes.started).count();
  eta.add(r.wall_s);
  r.eta_s = eta.secondsLeft(run.total_generations - gen - 1);
  recordGeneration(run, population, r, validated, episodes.scores.episodes);
  result.last_succeeded = r.tally.succeeded;
  if (run.options.on_generation) run.options.on_generation(r);
  return true;
}

}  // namespace

Config runConfig(const std::string& dir) {
  const fs::path ini = fs::path(dir) / "config.ini";
  if (!fs::exists(ini)) throw UsageError(dir + " holds no run (no config.ini)");
  return Config::load({ini.string()}, {}, configBeforeNewerSettings());
}

double GenerationEta::secondsLeft(int generations_left) const {
  const std::size_t n = std::min(count_, recent_.size());
  if (n == 0) return 0;
  double sum = 0;
  for (std::size_t k = 0; k < n; ++k) sum += recent_[k];
  return sum / static_cast<double>(n) * generations_left;
}

TrainResult train(const Config& given, const TrainOptions& o) {
  const auto wall_start = clock_type::now();
  if (o.threads < 1) throw UsageError("--threads must be at least 1");
  TrainingRun run(given, o);
  // the workers' threads live as long as the run
  LocalFarm workers(run.setup, workersFor(run.setup, o.threads));
  RunFarms farms(run, workers);
  TrainResult result;
  EpisodeEvaluator episodes(*farms.farm, run.setup, o.stop);
  GenerationEta eta;
  neat::EvolveCallbacks each;
  each.on_generation = [&](const neat::Population& population, const neat::GenerationStats& st) {
    return finishGeneration(run, farms, episodes, eta, population, st, result);
  };
  const int every = run.config.getInt("train.checkpoint_every");
  each.on_bred = [&](const neat::Population& population) {
    const int gen = population.generation();
    if (gen % every == 0 || gen == run.total_generations) {
      writeCheckpoint(run.dir.checkpoint(), population, run.champion, run.evaluations,
                      run.config_ini);
    }
  };
  const auto evolved = neat::evolve(*run.population, episodes, run.total_generations, each);
  if (evolved.stopped && episodes.scores.interrupted) result.interrupted = true;

  result.generations_done = run.population->generation();
  result.evaluations = run.evaluations;
  if (run.champion.present) {
    result.champion_generation = run.champion.pilot.generation;
    result.champion_fitness = run.champion.pilot.genome.fitness;
    result.champion_validation = run.champion.pilot.validation;
    if (!result.interrupted) replayChampion(run, workers, result);
  }
  result.wall_s = std::chrono::duration<double>(clock_type::now() - wall_start).count();
  return result;
}

}  // namespace host
