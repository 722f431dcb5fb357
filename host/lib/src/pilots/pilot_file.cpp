#include "neatpilot/host/pilots/pilot_file.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "neatpilot/fwexport/text_file.hpp"
#include "neatpilot/neat/genome_json.hpp"

namespace host {
namespace {

constexpr const char* kFormat = "neatpilot-pilot";
constexpr int kVersion = 1;

}  // namespace

nlohmann::json validationToJson(const ValidationScore& v) {
  return {{"episodes", v.episodes},
          {"succeeded", v.succeeded},
          {"completed", v.completed},
          {"fitness", v.fitness}};
}

ValidationScore validationFromJson(const nlohmann::json& j) {
  ValidationScore v;
  v.episodes = j.at("episodes").get<int>();
  v.succeeded = j.at(j.contains("succeeded") ? "succeeded" : "hovered").get<int>();
  v.completed = j.at("completed").get<int>();
  v.fitness = j.at("fitness").get<double>();
  return v;
}

std::string readFileText(const std::string& path, std::size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::string text;
  std::array<char, 1 << 16> chunk;
  while (in) {
    in.read(chunk.data(), chunk.size());
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes) {
      throw InputTooLarge(path + ": larger than " + std::to_string(max_bytes >> 20) +
                          " MiB, more than a file of its kind holds; is it the right file?");
    }
  }
  if (in.bad()) throw std::runtime_error("reading " + path + " failed");
  return text;
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  fwexport::writeTextFile(path, text);
}

void writePilotFile(const std::string& path, const PilotFile& p) {
  nlohmann::json extras = nlohmann::json::array();
  for (const auto e : p.io.extras) extras.push_back(extraInputName(e));
  nlohmann::json j{{"format", kFormat},
                   {"version", kVersion},
                   {"generation", p.generation},
                   {"episode_seed", std::to_string(p.episode_seed)},
                   {"inputs", p.io.inputNames()},
                   {"outputs", {"throttle", "yaw", "pitch", "roll"}},
                   {"io",
                    {{"acc_scale", p.io.acc_scale},
                     {"gyro_scale", p.io.gyro_scale},
                     {"rc_min_us", p.io.rc_min_us},
                     {"rc_max_us", p.io.rc_max_us},
                     {"yaw", p.io.yaw_centred ? "centred" : "network"},
                     {"extra_inputs", extras},
                     {"bias_input", p.io.network.bias},
                     {"propagation", neat::propagationName(p.io.network.propagation)}}},
                   {"genome", neat::genomeToJson(p.genome)}};
  if (p.validation.episodes > 0) {
    j["validation"] = validationToJson(p.validation);
  }
  if (!p.sources_sha256.empty()) j["sources_sha256"] = p.sources_sha256;
  if (!p.profile.empty()) j["profile"] = p.profile;
  writeFileAtomically(path, j.dump(1) + "\n");
}

PilotFile readPilotFile(const std::string& path) {
  // bad input (exit 2), as a pilot file refused for its content is
  if (std::filesystem::is_directory(path)) {
    throw neat::FormatError(path + ": a directory, not a pilot file");
  }
  std::string text;
  try {
    text = readFileText(path, kMaxPilotBytes);
  } catch (const InputTooLarge& e) {
    throw neat::FormatError(e.what());
  } catch (const std::runtime_error&) {
    throw neat::FormatError(path + ": cannot read the pilot file");
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw neat::FormatError(path + ": not JSON (" + e.what() + ")");
  }
  auto fail = [&](const std::string& why) { throw neat::FormatError(path + ": " + why); };
  if (!j.is_object()) fail("not a pilot file");
  if (j.value("format", "") != kFormat) fail("format must be \"neatpilot-pilot\"");
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"] != kVersion) {
    fail("version must be " + std::to_string(kVersion));
  }
  PilotFile p;
  try {
    p.generation = j.at("generation").get<int>();
    p.episode_seed = std::stoull(j.at("episode_seed").get<std::string>());
    const auto& io = j.at("io");
    p.io.acc_scale = io.at("acc_scale").get<double>();
    p.io.gyro_scale = io.at("gyro_scale").get<double>();
    p.io.rc_min_us = io.at("rc_min_us").get<double>();
    p.io.rc_max_us = io.at("rc_max_us").get<double>();
    const std::string yaw = io.value("yaw", "network");
    if (yaw != "network" && yaw != "centred") fail("io.yaw must be network or centred");
    p.io.yaw_centred = yaw == "centred";
    for (const auto& e : io.at("extra_inputs")) {
      const auto name = e.get<std::string>();
      const auto found = extraInputFromName(name);
      if (!found) fail("io.extra_inputs: unknown input '" + name + "'");
      p.io.extras.push_back(*found);
    }
    // files written before these were parameters flew with a bias of 1 in order
    p.io.network.bias = io.value("bias_input", 1.0);
    if (!std::isfinite(p.io.network.bias) || std::abs(p.io.network.bias) > 64) {
      fail("io.bias_input must be within +-64");
    }
    const std::string propagation = io.value("propagation", "in_order");
    const auto found_propagation = neat::propagationFromName(propagation);
    if (!found_propagation) fail("io.propagation must be in_order or synchronous");
    p.io.network.propagation = *found_propagation;
    if (j.contains("validation")) {
      p.validation = validationFromJson(j.at("validation"));
      if (p.validation.episodes < 1 || p.validation.succeeded < 0 ||
          p.validation.succeeded > p.validation.episodes || p.validation.completed < 0 ||
          p.validation.completed > p.validation.episodes) {
        fail("validation: counts out of range");
      }
    }
    if (j.contains("sources_sha256")) {
      for (const auto& [name, digest] : j.at("sources_sha256").items()) {
        const auto hex = digest.get<std::string>();
        if (hex.size() != 64 || hex.find_first_not_of("0123456789abcdef") != std::string::npos) {
          fail("sources_sha256." + name + ": not a SHA-256 in lower-case hex");
        }
        p.sources_sha256[name] = hex;
      }
    }
    if (j.contains("profile")) {
      for (const auto& [key, value] : j.at("profile").items()) {
        p.profile.emplace(key, value.get<std::string>());
      }
      if (const auto why = profileProblem(p.profile); !why.empty()) fail("profile: " + why);
    }
  } catch (const nlohmann::json::exception& e) {
    fail(std::string("bad or missing field (") + e.what() + ")");
  } catch (const std::logic_error&) {
    fail("episode_seed must be a decimal integer in a string");
  }
  if (const auto why = pilotIoProblem(p.io); !why.empty()) fail("io: " + why);
  if (!j.contains("genome")) fail("genome is missing");
  p.genome = neat::genomeFromJson(j["genome"], path + ": genome");
  if (p.genome.inputs != p.io.inputCount() || p.genome.outputs != kPilotOutputs) {
    fail("the genome's inputs and outputs do not match its io section");
  }
  return p;
}

}  // namespace host
