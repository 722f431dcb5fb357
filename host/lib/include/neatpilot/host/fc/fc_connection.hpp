// Opens an FC backend by its --fc name: the in-process loopback, INAV HITL over serial or TCP.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "neatpilot/hil/backends/betaflight_sitl_backend.hpp"
#include "neatpilot/hil/backends/fc_backend.hpp"
#include "neatpilot/hil/backends/inav_hitl_backend.hpp"
#include "neatpilot/hil/backends/loopback_backend.hpp"
#include "neatpilot/host/config/config.hpp"
#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/host/fc/fc_settings.hpp"
#include "neatpilot/host/fc/managed_sitl.hpp"

namespace host {

/// Everything one backend needs, owned together.
struct FcConnection {
  // first, so that it outlives the links to it: the SITL neatpilot started (sitl.binary)
  std::unique_ptr<ManagedSitl> sitl;
  std::unique_ptr<msp::Transport> transport;  // INAV over serial or TCP
  std::unique_ptr<hil::FcBackend> backend;
  hil::LoopbackBackend* loopback = nullptr;  // `backend` when it is the in-process loopback
  std::vector<std::string> provisioned;      // inav-sitl: what was set on a fresh eeprom
};

/// Throws UsageError for backends this build cannot drive yet, TransportError when the port or
/// host cannot be opened. Every wait on a real FC gives up once `stop` turns true
/// (ClientError(Interrupted)); the in-process loopback never waits.
std::unique_ptr<FcConnection> openFc(const FcAddress& address, const FcSettings& settings,
                                     bool provision, const std::atomic<bool>* stop = nullptr);
/// The same with the settings compiled from `config`.
std::unique_ptr<FcConnection> openFc(const FcAddress& address, const Config& config, bool provision,
                                     const std::atomic<bool>* stop = nullptr);

}  // namespace host
