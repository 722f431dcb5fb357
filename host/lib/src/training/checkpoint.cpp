#include "neatpilot/host/training/checkpoint.hpp"

#include <exception>

#include "neatpilot/neat/genome_json.hpp"

namespace host {
namespace {

constexpr const char* kCheckpointFormat = "neatpilot-checkpoint";
constexpr int kCheckpointVersion = 1;

}  // namespace

void writeCheckpoint(const std::filesystem::path& path, const neat::Population& population,
                     const Champion& champion, std::int64_t evaluations,
                     const std::string& config_ini) {
  nlohmann::json champion_json = nullptr;
  if (champion.present) {
    champion_json = {{"generation", champion.pilot.generation},
                     {"episode_seed", std::to_string(champion.pilot.episode_seed)},
                     {"validation", validationToJson(champion.pilot.validation)},
                     {"genome", neat::genomeToJson(champion.pilot.genome)}};
    if (champion.reflight_fitness) champion_json["reflight_fitness"] = *champion.reflight_fitness;
  }
  const nlohmann::json j{
      {"format", kCheckpointFormat}, {"version", kCheckpointVersion},
      {"evaluations", evaluations},  {"config", config_ini},
      {"champion", champion_json},   {"population", neat::populationToJson(population.save())}};
  writeFileAtomically(path.string(), j.dump() + "\n");
}

Checkpoint readCheckpoint(const std::filesystem::path& path, const PilotIo& io) {
  const std::string where = path.string();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(readFileText(where));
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
  if (j.contains("config") && j["config"].is_string()) {
    c.config_ini = j["config"].get<std::string>();
  }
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
      c.champion.pilot.validation = validationFromJson(ch.at("validation"));
    } catch (const std::exception&) {
      fail("champion.generation, episode_seed or validation is bad");
    }
    if (!ch.contains("genome")) fail("champion.genome is missing");
    c.champion.pilot.genome = neat::genomeFromJson(ch["genome"], where + ": champion.genome");
    if (ch.contains("reflight_fitness")) {
      if (!ch["reflight_fitness"].is_number()) fail("champion.reflight_fitness is not a number");
      c.champion.reflight_fitness = ch["reflight_fitness"].get<double>();
    }
    c.champion.pilot.io = io;
  }
  return c;
}

}  // namespace host
