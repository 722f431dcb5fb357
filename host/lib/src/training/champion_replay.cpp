#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

#include <nlohmann/json.hpp>

#include "neatpilot/host/episode/flight_log.hpp"
#include "neatpilot/host/episode/telemetry_csv.hpp"
#include "neatpilot/host/training/training_run.hpp"

namespace host {
namespace {

namespace fs = std::filesystem;

void writeSummary(const TrainingRun& run, const EpisodeOutcome& replay, const TrainResult& result) {
  const auto& fitness = replay.fitness;
  nlohmann::json terms;
  for (std::size_t k = 0; k < fitness.term_names.size(); ++k) {
    terms[std::string(fitness.term_names[k])] = fitness.terms[k];
  }
  const nlohmann::json summary{
      {"generations", result.generations_done},
      {"evaluations", run.evaluations},
      {"champion_generation", result.champion_generation},
      {"champion_fitness", result.champion_fitness},
      {"champion_validation", validationToJson(run.champion.pilot.validation)},
      {"replay_seed", std::to_string(run.champion.pilot.episode_seed)},
      {"replay_fitness", fitness.total},
      {"replay_end", hil::sessionEndName(replay.session.end)},
      {"replay_flown_s", replay.session.flown_s},
      {"replay_succeeded", fitness.succeeded},
      {"replay_mean_distance_m", fitness.mean_distance_m},
      {"replay_max_distance_m", fitness.max_distance_m},
      {"terms", terms}};
  writeFileAtomically(run.dir.summary().string(), summary.dump(2) + "\n");
}

}  // namespace

void replayChampion(const TrainingRun& run, LocalFarm& farm, TrainResult& result) {
  // through a temporary, so that a full disk leaves no half file
  const auto telemetry_path = run.dir.championTelemetry();
  const auto telemetry_tmp = fs::path(telemetry_path.string() + ".tmp");
  TelemetryCsv telemetry(telemetry_tmp.string());
  BlackboxFiles blackbox(run.dir.championBlackbox().string(), "",
                         blackboxSpecFor(run.config, farm.backend(0)));
  TelemetryTee sinks(&telemetry, &blackbox.sink());
  const auto& pilot = run.champion.pilot;
  const auto replay = farm.flyGenome(0, pilot.genome, pilot.episode_seed, &sinks, run.options.stop);
  try {
    telemetry.finish();
  } catch (const std::runtime_error&) {
    std::error_code ignored;
    fs::remove(telemetry_tmp, ignored);
    throw std::runtime_error("writing " + telemetry_path.string() + " failed (disk full?)");
  }
  fs::rename(telemetry_tmp, telemetry_path);
  blackbox.finish();
  result.champion_breakdown = replay.fitness;
  writeSummary(run, replay, result);
}

}  // namespace host
