// A run's champion flown again on the loopback, its telemetry as CSV text: the flight the live
// report replays while the run trains. The loopback whatever the run's FC, so that a run on a
// bench FC is never disturbed by a browser.
#pragma once

#include <atomic>
#include <string>

namespace host {

/// Throws UsageError when the run has no champion yet, and what reading its files throws.
std::string flyChampionAgain(const std::string& run_dir, const std::atomic<bool>* stop);

}  // namespace host
