#include "pilots/pilot_config.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>

#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/host/pilots/pilot_file.hpp"

namespace cli {

void addProfileOptions(po::options_description& desc, ProfileOptions& opts) {
  desc.add_options()("profile", po::value(&opts.profile_file),
                     "fly the profile of this pilot file (champion.json or an export's "
                     "pilot.json), e.g. for --pilot firmware or baseline")(
      "strict-profile", po::bool_switch(&opts.strict),
      "refuse a --config or --set that changes a setting of the pilot's profile");
}

std::string pilotFileOf(const std::string& pilot_name) {
  if (pilot_name.rfind("genome:", 0) == 0) return pilot_name.substr(7);
  if (pilot_name.rfind("exported:", 0) == 0) {
    return (std::filesystem::path(pilot_name.substr(9)) / "pilot.json").string();
  }
  return {};
}

host::Config setUpForPilot(const CommonOptions& common, const ProfileOptions& opts,
                           const std::string& pilot_file) {
  const std::string file = opts.profile_file.empty() ? pilot_file : opts.profile_file;
  if (file.empty()) {
    if (opts.strict) throw host::UsageError("--strict-profile: this pilot has no pilot file");
    return setUp(common);
  }
  setUpLogging(common);
  const auto pilot = host::readPilotFile(file);
  if (pilot.profile.empty()) {
    if (opts.strict) {
      throw host::UsageError("--strict-profile: " + file + " carries no profile");
    }
    spdlog::warn(
        "{} carries no profile (written before pilot files recorded one): it flies the "
        "configuration given here; give its run's config.ini with --config",
        file);
    return host::Config::load(common.config_files, overridesOf(common));
  }
  auto pc = host::configForPilot(pilot.profile, common.config_files, overridesOf(common));
  std::string listed;
  for (const auto& o : pc.overrides) {
    spdlog::warn("overrides the pilot's profile: {}: {} -> {}", o.key, o.pilot_value,
                 o.flight_value);
    listed += (listed.empty() ? "" : ", ") + o.key;
  }
  if (opts.strict && !pc.overrides.empty()) {
    throw host::UsageError("--strict-profile: --config/--set change the pilot's profile (" +
                           listed + ")");
  }
  return std::move(pc.config);
}

}  // namespace cli
