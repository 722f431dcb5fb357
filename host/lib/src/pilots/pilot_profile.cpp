#include "neatpilot/host/pilots/pilot_profile.hpp"

#include <array>

#include "neatpilot/host/config/settings_history.hpp"

namespace host {
namespace {

// sections whose every key shapes the flight; the rest (bench, msp, neat, ports, serial, sitl,
// train) are about how a pilot is bred or how this machine reaches its FC
constexpr std::array<std::string_view, 14> kFlightSections{
    "airframe",  "bounds",   "fc",  "fitness",      "hitl", "imu",       "pilot",
    "randomize", "scenario", "sim", "takeoff_land", "task", "waypoints", "wind"};

}  // namespace

bool isProfileKey(std::string_view key) {
  const auto section = key.substr(0, key.find('.'));
  for (const auto s : kFlightSections) {
    if (s == section) return true;
  }
  return false;
}

PilotProfile profileOf(const Config& c) {
  PilotProfile p;
  for (const auto& s : settingsTable()) {
    if (isProfileKey(s.key)) p.emplace(std::string(s.key), c.getString(s.key));
  }
  return p;
}

std::string profileProblem(const PilotProfile& profile) {
  Config scratch;
  for (const auto& [key, value] : profile) {
    if (!isProfileKey(key)) return "'" + key + "' is not a setting of the flight";
    try {
      scratch.set(key, value, "profile");
    } catch (const ConfigError& e) {
      return e.what();
    }
  }
  return {};
}

PilotConfig configForPilot(const PilotProfile& profile, const std::vector<std::string>& files,
                           const std::vector<std::string>& overrides) {
  // a file without a profile flies the configuration it is given
  Config base = profile.empty() ? Config() : configBeforeNewerSettings();
  for (const auto& [key, value] : profile) base.set(key, value, "the pilot's profile");
  PilotConfig out{Config::load(files, overrides, base), {}};
  for (const auto& [key, value] : profile) {
    const auto& now = out.config.getString(key);
    if (now != value) out.overrides.push_back({key, value, now});
  }
  return out;
}

}  // namespace host
