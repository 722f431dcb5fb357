#include "neatpilot/host/training/trainer.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>

#include "neatpilot/host/episode/telemetry_csv.hpp"
#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/host/pilots/pilot_file.hpp"
#include "neatpilot/host/training/generation_scoring.hpp"
#include "neatpilot/host/training/reflight.hpp"
#include "neatpilot/host/training/run_directory.hpp"
#include "neatpilot/host/training/run_lock.hpp"
#include "neatpilot/neat/evolve.hpp"
#include "neatpilot/neat/genome_json.hpp"

namespace host {
namespace {

namespace fs = std::filesystem;
using clock_type = std::chrono::steady_clock;

constexpr const char* kCheckpointFormat = "neatpilot-checkpoint";
constexpr int kCheckpointVersion = 1;

// every species' member count, age in generations and id, largest first, space-separated
void speciesColumns(const neat::Population& pop, GenerationRow& row) {
  struct SpeciesCount {
    std::size_t size;
    int age;
    std::int64_t id;
  };
  std::vector<SpeciesCount> counts;
  for (const auto& sp : pop.species()) {
    counts.push_back({sp.members.size(), pop.generation() - sp.created, sp.id});
  }
  std::stable_sort(counts.begin(), counts.end(),
                   [](const auto& a, const auto& b) { return a.size > b.size; });
  std::string sizes, ages, ids;
  for (const auto& c : counts) {
    const char* sep = sizes.empty() ? "" : " ";
    sizes += sep + std::to_string(c.size);
    ages += sep + std::to_string(c.age);
    ids += sep + std::to_string(c.id);
  }
  row.species_sizes = sizes;
  row.species_ages = ages;
  row.species_ids = ids;
}

// One generation's episodes on the runners: the task neat::evolve() runs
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

struct Champion {
  bool present = false;
  PilotFile pilot;
};

struct Checkpoint {
  neat::Population::Saved population;
  Champion champion;
  std::int64_t evaluations = 0;
  std::string config_ini;  // the configuration the run was made with (empty: an older checkpoint)
};

void writeCheckpoint(const fs::path& p, const neat::Population& pop, const Champion& champ,
                     std::int64_t evaluations, const std::string& config_ini) {
  nlohmann::json champion = nullptr;
  if (champ.present) {
    const auto& v = champ.pilot.validation;
    champion = {{"generation", champ.pilot.generation},
                {"episode_seed", std::to_string(champ.pilot.episode_seed)},
                {"validation",
                 {{"episodes", v.episodes},
                  {"succeeded", v.succeeded},
                  {"completed", v.completed},
                  {"fitness", v.fitness}}},
                {"genome", neat::genomeToJson(champ.pilot.genome)}};
  }
  const nlohmann::json j{
      {"format", kCheckpointFormat}, {"version", kCheckpointVersion},
      {"evaluations", evaluations},  {"config", config_ini},
      {"champion", champion},        {"population", neat::populationToJson(pop.save())}};
  writeFileAtomically(p.string(), j.dump() + "\n");
}

Checkpoint readCheckpoint(const fs::path& p, const PilotIo& io) {
  const std::string where = p.string();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(readFileText(p.string()));
  } catch (const nlohmann::json::parse_error& e) {
    throw neat::FormatError(where + ": not JSON (" + e.what() + ")");
  }
  auto fail = [&](const std::string& why) { throw neat::FormatError(where + ": " + why); };
  if (!j.is_object() || j.value("format", "") != kCheckpointFormat) {
    fail("not a neatpilot checkpoint");
  }
  if (j.value("version", -1) != kCheckpointVersion) {
    fail("version must be " + std::to_string(kCheckpointVersion));
  }
  Checkpoint c;
  if (j.contains("config") && j["config"].is_string())
    c.config_ini = j["config"].get<std::string>();
  if (!j.contains("evaluations") || !j["evaluations"].is_number_integer()) {
    fail("evaluations is missing");
  }
  c.evaluations = j["evaluations"].get<std::int64_t>();
  if (!j.contains("population")) fail("population is missing");
  c.population = neat::populationFromJson(j["population"], where + ": population");
  if (j.contains("champion") && j["champion"].is_object()) {
    const auto& ch = j["champion"];
    c.champion.present = true;
    try {
      c.champion.pilot.generation = ch.at("generation").get<int>();
      c.champion.pilot.episode_seed = std::stoull(ch.at("episode_seed").get<std::string>());
      auto& v = c.champion.pilot.validation;
      const auto& jv = ch.at("validation");
      v.episodes = jv.at("episodes").get<int>();
      // files of earlier versions say "hovered"
      v.succeeded = jv.at(jv.contains("succeeded") ? "succeeded" : "hovered").get<int>();
      v.completed = jv.at("completed").get<int>();
      v.fitness = jv.at("fitness").get<double>();
    } catch (const std::exception&) {
      fail("champion.generation, episode_seed or validation is bad");
    }
    if (!ch.contains("genome")) fail("champion.genome is missing");
    c.champion.pilot.genome = neat::genomeFromJson(ch["genome"], where + ": champion.genome");
    c.champion.pilot.io = io;
  }
  return c;
}

}  // namespace

Config runConfig(const std::string& dir) {
  const fs::path ini = fs::path(dir) / "config.ini";
  if (!fs::exists(ini)) throw UsageError(dir + " holds no run (no config.ini)");
  return Config::load({ini.string()}, {});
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
  const fs::path dir(o.out_dir);
  const RunDirectory run(dir);
  const fs::path checkpoint_path = run.checkpoint();
  const fs::path champion_path = run.champion();
  const Config config = o.resume ? runConfig(o.out_dir) : given;
  const std::string config_ini = config.toIni();
  const TrainingSetup setup = trainingSetupFrom(config, config.getString("train.fc"));
  const int total = o.generations > 0 ? o.generations : config.getInt("train.generations");
  if (o.threads < 1) throw UsageError("--threads must be at least 1");
  const bool hybrid = !setup.reflight_fcs.empty();

  // two trains on one directory would interleave their rows: the second is refused
  if (!o.resume) fs::create_directories(dir);
  const RunLock lock(dir.string());

  std::unique_ptr<neat::Population> pop;
  Champion champion;
  std::int64_t evaluations = 0;
  if (o.resume) {
    if (!fs::exists(checkpoint_path)) {
      throw UsageError(o.out_dir + " has no checkpoint.json to resume from");
    }
    auto cp = readCheckpoint(checkpoint_path, setup.io);
    // a config.ini edited since the run began would continue a different run than it started
    if (!cp.config_ini.empty() && cp.config_ini != config_ini) {
      throw UsageError(o.out_dir +
                       "/config.ini is not the configuration this run was made with; "
                       "restore it, or start a new run with --config " +
                       o.out_dir + "/config.ini --out NEWDIR");
    }
    if (o.generations > 0 && o.generations < cp.population.generation) {
      throw UsageError("--generations " + std::to_string(o.generations) + ": " + o.out_dir +
                       " has done " + std::to_string(cp.population.generation) +
                       " generations already; give more to extend it, or none to finish it");
    }
    pop = std::make_unique<neat::Population>(setup.neat, std::move(cp.population));
    champion = std::move(cp.champion);
    evaluations = cp.evaluations;
    run.keepCsvRows(pop->generation(), hybrid);
  } else {
    if (fs::exists(checkpoint_path)) {
      throw UsageError(o.out_dir + " already holds a run; continue it with --resume " + o.out_dir +
                       " or choose another --out");
    }
    writeFileAtomically(run.config().string(), config_ini);
    run.startCsvFiles(hybrid);
    pop = std::make_unique<neat::Population>(setup.neat, setup.seed);
    std::string seeds = "index,seed\n";
    const auto held_out = validationEpisodeSeeds(setup);
    for (std::size_t i = 0; i < held_out.size(); ++i) {
      seeds += std::to_string(i) + "," + std::to_string(held_out[i]) + "\n";
    }
    writeFileAtomically(run.validationSeeds().string(), seeds);
    writeCheckpoint(checkpoint_path, *pop, champion, evaluations, config_ini);
  }

  // the workers' threads live as long as the run
  EvaluatorPool runners(setup, workersFor(setup, o.threads));
  // hybrid: a bench of its own for the re-flights, its setup alive as long as its workers
  const TrainingSetup reflight_setup = withFcs(setup, setup.reflight_fcs);
  std::unique_ptr<EvaluatorPool> reflight_pool;
  std::unique_ptr<EpisodeFarm> reflight_farm;
  if (hybrid) {
    reflight_pool = std::make_unique<EvaluatorPool>(reflight_setup, workersFor(reflight_setup, 1));
    reflight_farm = std::make_unique<LocalFarm>(*reflight_pool);
  }
  const std::unique_ptr<EpisodeFarm> farm =
      o.make_farm ? o.make_farm(runners, config_ini) : std::make_unique<LocalFarm>(runners);

  TrainResult result;
  const int every = config.getInt("train.checkpoint_every");
  const auto validation_seeds = validationEpisodeSeeds(setup);
  GenerationEta eta;
  EpisodeEvaluator episodes(*farm, setup, o.stop);
  neat::EvolveCallbacks each;
  each.on_generation = [&](const neat::Population& population, const neat::GenerationStats& st) {
    const int gen = population.generation();  // from 0 here; files and the console count from 1
    const int number = gen + 1;
    const auto& genomes = population.genomes();
    const auto& scores = episodes.scores;
    GenerationReport r;
    r.generations_total = total;
    r.completed = scores.completed;
    r.succeeded = scores.succeeded;
    r.crashes = scores.crashes;
    r.boundary_exits = scores.boundary_exits;
    r.deflection_events = scores.deflection_events;
    r.alignment_events = scores.alignment_events;
    evaluations += scores.episodes;

    GenerationRow row;
    // held-out validation of the generation's best: the champion is the best there
    ValidationResult validated;
    if (!validation_seeds.empty()) {
      validated = validateBest(*farm, setup, genomes, validation_seeds, o.stop);
      if (validated.interrupted) {
        result.interrupted = true;
        return false;
      }
      evaluations += validated.episodes;
      row.validated = true;
      row.validation_fitness = validated.score.fitness;
      row.validation_succeeded = validated.score.succeeded;
      row.validation_completed = validated.score.completed;
    }
    if (hybrid && number % setup.reflight_every == 0) {
      auto reflown = reflyBest(*reflight_farm, setup, genomes, gen, o.stop);
      if (reflown.interrupted) {
        result.interrupted = true;
        return false;
      }
      r.reflights = std::move(reflown.rows);
    }
    const auto& best_validated = validated.best;
    const auto& best_score = validated.score;
    r.stats = st;
    r.evaluations = evaluations;
    // the champion file carries the flight it was bred for, so that it flies alone
    const auto crown = [&](const neat::Genome& best, const ValidationScore& score) {
      champion.present = true;
      champion.pilot = {best,
                        setup.io,
                        number,
                        trainingEpisodeSeed(setup.seed, gen, 0),
                        score,
                        {},
                        profileOf(setup.config)};
      writePilotFile(champion_path.string(), champion.pilot);
    };
    if (best_validated) {
      const auto& best = genomes[*best_validated];
      if (!champion.present || best_score.better(champion.pilot.validation)) {
        crown(best, best_score);
      }
    } else {
      const auto& best = genomes[r.stats.best_index];
      if (!champion.present || best.fitness > champion.pilot.genome.fitness) crown(best, {});
    }
    r.champion_fitness = champion.pilot.genome.fitness;
    r.champion_validation = champion.pilot.validation;
    r.validation_best = best_score;
    r.wall_s = std::chrono::duration<double>(clock_type::now() - episodes.started).count();
    eta.add(r.wall_s);
    r.eta_s = eta.secondsLeft(total - gen - 1);
    row.generation = number;
    row.best_fitness = st.best_fitness;
    row.mean_fitness = st.mean_fitness;
    row.median_fitness = st.median_fitness;
    row.completed = r.completed;
    row.succeeded = r.succeeded;
    row.crashes = r.crashes;
    row.boundary_exits = r.boundary_exits;
    row.deflection_events = r.deflection_events;
    row.alignment_events = r.alignment_events;
    row.mean_complexity = st.mean_complexity;
    row.best_complexity = st.best_complexity;
    row.species = st.species;
    row.compatibility_threshold = st.compatibility_threshold;
    row.evaluations = evaluations;
    speciesColumns(population, row);
    run.append(row);
    for (const auto& reflight : r.reflights) run.append(reflight);
    run.append(TimingRow{number, r.wall_s,
                         r.wall_s > 0 ? static_cast<double>(scores.episodes) / r.wall_s : 0.0});
    result.last_succeeded = r.succeeded;
    if (o.on_generation) o.on_generation(r);
    return true;
  };
  each.on_bred = [&](const neat::Population& population) {
    if (population.generation() % every == 0 || population.generation() == total) {
      writeCheckpoint(checkpoint_path, population, champion, evaluations, config_ini);
    }
  };
  if (neat::evolve(*pop, episodes, total, each).stopped && episodes.scores.interrupted) {
    result.interrupted = true;
  }

  result.generations_done = pop->generation();
  result.evaluations = evaluations;
  if (champion.present) {
    result.champion_generation = champion.pilot.generation;
    result.champion_fitness = champion.pilot.genome.fitness;
    result.champion_validation = champion.pilot.validation;
  }
  if (!result.interrupted && champion.present) {
    // the champion's own episode again, recorded (the first of its generation's training
    // episodes), through a temporary so that a full disk leaves no half file
    const auto telemetry_path = run.championTelemetry();
    const auto telemetry_tmp = fs::path(telemetry_path.string() + ".tmp");
    TelemetryCsv telemetry(telemetry_tmp.string());
    const auto replay = runners.runner(0).fly(champion.pilot.genome, champion.pilot.episode_seed,
                                              &telemetry, o.stop);
    try {
      telemetry.finish();
    } catch (const std::runtime_error&) {
      std::error_code ignored;
      fs::remove(telemetry_tmp, ignored);
      throw std::runtime_error("writing " + telemetry_path.string() + " failed (disk full?)");
    }
    fs::rename(telemetry_tmp, telemetry_path);
    result.champion_breakdown = replay.fitness;
    nlohmann::json terms;
    for (std::size_t k = 0; k < replay.fitness.term_names.size(); ++k) {
      terms[std::string(replay.fitness.term_names[k])] = replay.fitness.terms[k];
    }
    const nlohmann::json summary{{"generations", result.generations_done},
                                 {"evaluations", evaluations},
                                 {"champion_generation", result.champion_generation},
                                 {"champion_fitness", result.champion_fitness},
                                 {"champion_validation",
                                  {{"episodes", champion.pilot.validation.episodes},
                                   {"succeeded", champion.pilot.validation.succeeded},
                                   {"completed", champion.pilot.validation.completed},
                                   {"fitness", champion.pilot.validation.fitness}}},
                                 {"replay_seed", std::to_string(champion.pilot.episode_seed)},
                                 {"replay_fitness", replay.fitness.total},
                                 {"replay_end", hil::sessionEndName(replay.session.end)},
                                 {"replay_flown_s", replay.session.flown_s},
                                 {"replay_succeeded", replay.fitness.succeeded},
                                 {"replay_mean_distance_m", replay.fitness.mean_distance_m},
                                 {"replay_max_distance_m", replay.fitness.max_distance_m},
                                 {"terms", terms}};
    writeFileAtomically(run.summary().string(), summary.dump(2) + "\n");
  }
  result.wall_s = std::chrono::duration<double>(clock_type::now() - wall_start).count();
  return result;
}

}  // namespace host
