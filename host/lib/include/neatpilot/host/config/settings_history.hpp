// Settings added after files began to record every setting of a flight (a run's config.ini, a
// pilot file's profile). Such a file lacks the new key, and what it flew had not the feature:
// reading it with today's default would fly another FC.
#pragma once

#include "neatpilot/host/config/config.hpp"

namespace host {

/// The defaults, but each setting newer than the recorded files at the value those flew with:
/// the base to read a recorded file on, so that its keys win and its missing ones mean "before".
Config configBeforeNewerSettings();

}  // namespace host
