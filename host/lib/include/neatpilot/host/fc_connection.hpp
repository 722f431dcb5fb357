// Opens an FC backend by its --fc name: the in-process loopback, INAV HITL over serial or TCP.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "neatpilot/hil/betaflight_sitl_backend.hpp"
#include "neatpilot/hil/fc_backend.hpp"
#include "neatpilot/hil/inav_hitl_backend.hpp"
#include "neatpilot/hil/loopback_link.hpp"
#include "neatpilot/hil/virtual_fc.hpp"
#include "neatpilot/host/config.hpp"
#include "neatpilot/host/fc_address.hpp"

namespace host {

/// Everything one backend needs, owned together (the virtual FC and its link for the loopback).
struct FcConnection {
  hil::VirtualFcRuntime vfc_runtime;  // loopback only
  std::unique_ptr<hil::VirtualFc> vfc;
  std::unique_ptr<msp::Transport> transport;
  std::unique_ptr<hil::FcBackend> backend;
  std::vector<std::string> provisioned;  // inav-sitl: what was set on a fresh eeprom
};

/// Throws UsageError for backends this build cannot drive yet, TransportError when the port or
/// host cannot be opened. Every wait on a real FC gives up once `stop` turns true
/// (ClientError(Interrupted)); the in-process loopback never waits.
std::unique_ptr<FcConnection> openFc(const FcAddress& address, const Config& config, bool provision,
                                     const std::atomic<bool>* stop = nullptr);

}  // namespace host
