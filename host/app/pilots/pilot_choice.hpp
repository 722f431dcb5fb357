// The --pilot argument of fly and evaluate: baseline, genome:FILE, exported:DIR or firmware (a
// network built into the FC's firmware), turned into
// a factory of per-episode pilots (and, for an exported network, the pilot on board the FC).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "neatpilot/host/config/config.hpp"
#include "neatpilot/host/evaluation/evaluation.hpp"
#include "neatpilot/host/fc/fc_connection.hpp"
#include "neatpilot/host/pilots/export_pilot.hpp"
#include "neatpilot/host/pilots/pilot_file.hpp"

namespace cli {

struct PilotChoice {
  std::string name;
  std::optional<host::PilotFile> evolved;
  std::unique_ptr<host::ExportedOnboardPilot> onboard;
  int onboard_every = 1;  // FC loops per on-board network step
  host::PilotFactory make;
};

/// Throws UsageError for an unknown form or an exported pilot off the loopback. An exported
/// pilot with position inputs turns on hitl.gps in `config` (it reads the FC's GPS fix); its
/// sources must match export's SHA-256 unless `accept_edited_export`.
PilotChoice choosePilot(const std::string& name, const std::string& fc, host::Config& config,
                        bool accept_edited_export = false);

/// --pilot firmware on neatpilot's virtual FC as a device (vfc --pty / --tcp): it has no network
/// inside, so the flight would fly centred sticks; a UsageError, as on the loopback.
void refuseFirmwarePilotOnVirtualFc(const PilotChoice& choice, host::FcConnection& connection,
                                    const host::Config& config);

}  // namespace cli
