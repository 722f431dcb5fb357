// champion.json: an evolved genome with everything needed to fly it again or export it: the
// pilot's input scaling and stick mapping, the activation, where it came from, and the profile
// of the flight it was trained for.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "neatpilot/host/episode/genome_pilot.hpp"
#include "neatpilot/host/pilots/pilot_profile.hpp"
#include "neatpilot/neat/genome.hpp"

namespace host {

/// How a champion did on the run's held-out validation episodes (none when episodes is 0).
struct ValidationScore {
  int episodes = 0;
  int succeeded = 0, completed = 0;
  double fitness = 0;  // aggregated as training aggregates (train.aggregate)
  bool better(const ValidationScore& o) const {
    return fitness > o.fitness || (fitness == o.fitness && succeeded > o.succeeded);
  }
};

struct PilotFile {
  neat::Genome genome;  // genome.fitness: its training fitness
  PilotIo io;
  int generation = 0;  // the generation it was bred in, counted from 1 as train prints it
  std::uint64_t episode_seed = 0;  // its generation's first training episode
  ValidationScore validation;
  /// Only in an exported directory's pilot.json: file name -> SHA-256 (hex) of the generated
  /// sources as export wrote them.
  std::map<std::string, std::string> sources_sha256;
  /// The flight it was trained for; empty in a file written before profiles were recorded.
  PilotProfile profile;
};

/// The one JSON form of a validation score (pilot files, checkpoints, summary.json).
nlohmann::json validationToJson(const ValidationScore& v);
/// Throws nlohmann::json::exception for a missing or mistyped field; reads the "hovered" of
/// files written by earlier versions as "succeeded".
ValidationScore validationFromJson(const nlohmann::json& j);

/// Written atomically (a temporary file renamed over the old one).
void writePilotFile(const std::string& path, const PilotFile& p);
/// Throws neat::FormatError naming the file and the bad field, std::runtime_error when the file
/// cannot be read.
PilotFile readPilotFile(const std::string& path);

/// Writes text to path through a temporary file and a rename, so a reader (or a resumed run)
/// never sees half a file.
void writeFileAtomically(const std::string& path, const std::string& text);
/// A file past the size its kind can have (a device such as /dev/zero never ends): bad input.
class InputTooLarge : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Largest input files: a configuration, a pilot file, anything else (checkpoints, CSVs).
inline constexpr std::size_t kMaxConfigBytes = std::size_t{4} << 20;
inline constexpr std::size_t kMaxPilotBytes = std::size_t{64} << 20;
inline constexpr std::size_t kMaxInputBytes = std::size_t{256} << 20;

/// The whole file as bytes; std::runtime_error naming it when it cannot be read, InputTooLarge
/// when it holds more than max_bytes (read no further than that).
std::string readFileText(const std::string& path, std::size_t max_bytes = kMaxInputBytes);

}  // namespace host
