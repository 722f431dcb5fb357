#include "neatpilot/host/training/training_run.hpp"

#include <filesystem>
#include <utility>

#include "neatpilot/host/config/settings_history.hpp"

namespace host {
namespace {

namespace fs = std::filesystem;

Config configOf(const Config& given, const TrainOptions& o) {
  return o.resume ? runConfig(o.out_dir) : given;
}

}  // namespace

TrainingRun::TrainingRun(const Config& given, const TrainOptions& o)
    : options(o),
      config(configOf(given, o)),
      config_ini(config.toIni()),
      setup(trainingSetupFrom(config, config.getString("train.fc"))),
      total_generations(o.generations > 0 ? o.generations : config.getInt("train.generations")),
      dir(fs::path(o.out_dir)),
      validation_seeds(validationEpisodeSeeds(setup)) {
  // two trains on one directory would interleave their rows: the second is refused
  if (!o.resume) fs::create_directories(dir.path());
  lock_ = std::make_unique<RunLock>(dir.path().string());
  if (o.resume) {
    resume();
  } else {
    start();
  }
}

void TrainingRun::start() {
  if (fs::exists(dir.checkpoint())) {
    throw UsageError(options.out_dir + " already holds a run; continue it with --resume " +
                     options.out_dir + " or choose another --out");
  }
  writeFileAtomically(dir.config().string(), config_ini);
  dir.startCsvFiles(hybrid());
  population = std::make_unique<neat::Population>(setup.neat, setup.seed);
  std::string seeds = "index,seed\n";
  for (std::size_t i = 0; i < validation_seeds.size(); ++i) {
    seeds += std::to_string(i) + "," + std::to_string(validation_seeds[i]) + "\n";
  }
  writeFileAtomically(dir.validationSeeds().string(), seeds);
  writeCheckpoint(dir.checkpoint(), *population, champion, evaluations, config_ini);
}

void TrainingRun::resume() {
  const auto& out = options.out_dir;
  if (!fs::exists(dir.checkpoint()))
    throw UsageError(out + " has no checkpoint.json to resume from");
  auto saved = readCheckpoint(dir.checkpoint(), setup.io);
  // a config.ini edited since the run began would continue a different run than it started;
  // both are read alike, so that a setting added since then does not count as an edit
  Config recorded = configBeforeNewerSettings();
  if (!saved.config_ini.empty()) recorded.mergeIniText(saved.config_ini, "checkpoint.json");
  if (!saved.config_ini.empty() && recorded.toIni() != config_ini) {
    throw UsageError(out +
                     "/config.ini is not the configuration this run was made with; "
                     "restore it, or start a new run with --config " +
                     out + "/config.ini --out NEWDIR");
  }
  const int done = saved.population.generation;
  if (options.generations > 0 && options.generations < done) {
    throw UsageError("--generations " + std::to_string(options.generations) + ": " + out +
                     " has done " + std::to_string(done) +
                     " generations already; give more to extend it, or none to finish it");
  }
  population = std::make_unique<neat::Population>(setup.neat, std::move(saved.population));
  champion = std::move(saved.champion);
  evaluations = saved.evaluations;
  dir.keepCsvRows(population->generation(), hybrid());
}

}  // namespace host
