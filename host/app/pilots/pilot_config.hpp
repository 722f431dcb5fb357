// The configuration a flight of a pilot file uses: the profile the file carries (what the pilot
// was trained for), then --config and --set on top, each override of the profile printed.
#pragma once

#include <string>

#include "cli_common.hpp"

namespace cli {

struct ProfileOptions {
  std::string profile_file;  // a pilot file whose profile to fly (for baseline or firmware)
  bool strict = false;       // an override of the profile is an error
};

/// Adds --profile and --strict-profile.
void addProfileOptions(po::options_description& desc, ProfileOptions& opts);

/// The pilot file behind a --pilot argument: FILE of genome:FILE, DIR/pilot.json of
/// exported:DIR, empty for the others.
std::string pilotFileOf(const std::string& pilot_name);

/// setUp() for a flight of `pilot_file` (or of --profile's file; neither: plain setUp). Warns
/// when the file carries no profile; throws UsageError for an override under --strict-profile.
host::Config setUpForPilot(const CommonOptions& common, const ProfileOptions& opts,
                           const std::string& pilot_file);

}  // namespace cli
