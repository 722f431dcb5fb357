// What a pilot was trained to expect: the settings that decide what it sees and how the aircraft
// and the FC answer it (inputs and their scaling, the FC's tune and angle limit, the exchange
// rate, the task with its start and target, the airframe and the scenario). Recorded in every
// pilot file so that the pilot flies the same without its run's config.ini.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "neatpilot/host/config/config.hpp"

namespace host {

/// Setting key -> value as an INI file spells it; empty for a file written before profiles.
using PilotProfile = std::map<std::string, std::string, std::less<>>;

/// True for a key of the flight; false for training, NEAT, benchmarks and the machine's own
/// (serial speed, MSP time-outs, SITL speed), which a pilot does not depend on.
bool isProfileKey(std::string_view key);
/// The flight's keys of `c`.
PilotProfile profileOf(const Config& c);
/// Empty when every key is a profile key with a valid value, else why not (for a file's reader).
std::string profileProblem(const PilotProfile& profile);

/// A key whose value on this flight differs from the one the pilot was trained with.
struct ProfileOverride {
  std::string key, pilot_value, flight_value;
};

/// The configuration a pilot flies with: the defaults, then its profile, then `files` and
/// `overrides` in order. Each profile key those change is listed in the result's `overrides`.
/// A setting newer than the profile takes the value the pilot was trained with (the FC's
/// behaviour before the setting existed), not today's default.
struct PilotConfig {
  Config config;
  std::vector<ProfileOverride> overrides;
};
PilotConfig configForPilot(const PilotProfile& profile, const std::vector<std::string>& files,
                           const std::vector<std::string>& overrides);

}  // namespace host
