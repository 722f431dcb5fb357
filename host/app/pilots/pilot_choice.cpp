#include "pilots/pilot_choice.hpp"

#include <cmath>

#include "neatpilot/hil/fc/virtual_fc.hpp"
#include "neatpilot/hil/pilots/baseline_pilot.hpp"
#include "neatpilot/host/config/sim_config.hpp"
#include "neatpilot/host/episode/genome_pilot.hpp"
#include "neatpilot/host/tasks/task_spec.hpp"
#include "neatpilot/msp/messages.hpp"

namespace cli {

PilotChoice choosePilot(const std::string& name, const std::string& fc, host::Config& config,
                        bool accept_edited_export) {
  PilotChoice c;
  c.name = name;
  if (name.rfind("genome:", 0) == 0) {
    c.evolved = host::readPilotFile(name.substr(7));
    const auto genome = c.evolved->genome;
    const auto io = c.evolved->io;
    c.make = [genome, io] { return std::make_unique<host::GenomePilot>(genome, io); };
  } else if (name.rfind("exported:", 0) == 0) {
    if (fc != "loopback") {
      throw host::UsageError(
          "--pilot exported: flies on board the in-process virtual FC: use --fc loopback");
    }
    const auto spec = host::sessionSpecFrom(config);
    const auto task = host::taskSpecFrom(config);
    if (!std::holds_alternative<host::HoverTaskSpec>(task)) {
      throw host::UsageError(std::string("--pilot exported: the on-board pilot steers to one fixed "
                                         "target; task.kind ") +
                             host::taskName(task) + " moves it: use task.kind = hover");
    }
    c.onboard =
        host::loadExportedPilot(name.substr(9), host::firstTarget(task), accept_edited_export);
    // position inputs on board come from the FC's GPS fix, so the frames must carry one
    if (!c.onboard->extras().empty()) config.set("hitl.gps", "true", "the on-board pilot's inputs");
    c.onboard_every =
        static_cast<int>(std::lround(host::fcConfigFrom(config).loop_hz / spec.pilot_hz));
    // the network flies on board; the host only arms
    c.make = [] { return std::make_unique<hil::CentredSticksPilot>(); };
  } else if (name == "firmware") {
    if (fc == "loopback") {
      throw host::UsageError(
          "--pilot firmware flies the network built into the FC's firmware (neatpilot firmware "
          "build); the virtual FC has none: fly an export on board it with --pilot exported:DIR");
    }
    // a network in INAV may read the GPS fix that HITL supplies; Betaflight SITL ignores it
    config.set("hitl.gps", "true", "the firmware's network may read the GPS fix");
    // the host arms and raises AUX2; the firmware's network flies
    c.make = [] { return std::make_unique<hil::FirmwareNetworkPilot>(); };
  } else if (name == "baseline") {
    const auto fc_config = host::fcConfigFrom(config);
    const auto model = host::airframeModelFrom(config);
    c.make = [fc_config, model] { return std::make_unique<hil::BaselinePilot>(fc_config, model); };
  } else {
    throw host::UsageError("--pilot " + name +
                           ": use baseline, genome:FILE, exported:DIR or firmware");
  }
  return c;
}

void refuseFirmwarePilotOnVirtualFc(const PilotChoice& choice, host::FcConnection& connection,
                                    const host::Config& config) {
  if (choice.name != "firmware" || !connection.transport) return;
  msp::Client probe(*connection.transport, host::clientOptionsFrom(host::fcSettingsFrom(config)));
  if (probe.get<msp::FcVariant>().code == hil::kVirtualFcVariant) {
    throw host::UsageError(
        "--pilot firmware flies the network built into the FC's firmware; neatpilot's virtual "
        "FC has none: fly an export on board it with --pilot exported:DIR");
  }
}

}  // namespace cli
