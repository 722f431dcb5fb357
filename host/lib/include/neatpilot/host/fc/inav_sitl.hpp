// INAV SITL as a flight backend (--fc inav-sitl[:HOST]): a fresh eeprom is provisioned over MSP
// (receiver, ARM and ANGLE on AUX1, multirotor platform, Quad X mixer), saved, the SITL rebooted
// and reconnected, all in one run; then it flies over INAV HITL on TCP 5760 like a USB board.
#pragma once

#include <string>
#include <vector>

#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/host/fc/fc_settings.hpp"

namespace host {

/// Provisions the INAV SITL at `address` if it needs it and waits until it answers again.
/// Returns what it changed (empty when nothing was missing). Throws hil::FcNotReady when the
/// peer is not INAV SITL, msp::TransportError when it cannot be reached.
std::vector<std::string> prepareInavSitl(const FcAddress& address, const FcSettings& settings,
                                         const std::atomic<bool>* stop = nullptr);

}  // namespace host
