#include "neatpilot/host/evaluation/champion_flight.hpp"

#include <filesystem>

#include "neatpilot/host/episode/local_farm.hpp"
#include "neatpilot/host/episode/telemetry_csv.hpp"
#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/host/pilots/pilot_file.hpp"
#include "neatpilot/host/training/run_directory.hpp"
#include "neatpilot/host/training/trainer.hpp"
#include "neatpilot/host/training/training_setup.hpp"

namespace host {

std::string flyChampionAgain(const std::string& run_dir, const std::atomic<bool>* stop) {
  const RunDirectory run(run_dir);
  if (!std::filesystem::exists(run.champion())) {
    throw UsageError(run_dir + " has no champion yet");
  }
  const PilotFile champion = readPilotFile(run.champion().string());
  const TrainingSetup setup = trainingSetupFrom(runConfig(run_dir), "loopback");
  LocalFarm farm(setup, 1);
  TelemetryText telemetry;
  farm.flyGenome(0, champion.genome, champion.episode_seed, &telemetry, stop);
  return telemetry.text();
}

}  // namespace host
