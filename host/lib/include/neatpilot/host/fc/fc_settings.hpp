// What opening an FC reads of the configuration, compiled once (fcSettingsFrom) so that the
// workers that open FCs with it share typed values rather than the raw configuration.
#pragma once

#include <atomic>
#include <string>

#include "neatpilot/hil/backends/inav_setup.hpp"
#include "neatpilot/hil/fc/fc_config.hpp"
#include "neatpilot/host/config/config.hpp"
#include "neatpilot/msp/client.hpp"

namespace host {

struct FcSettings {
  hil::VirtualFcConfig virtual_fc;  // the loopback's FC, whose tune every other FC is matched to
  int msp_timeout_ms = 250;
  int msp_retries = 2;
  int msp_version = 1;
  int serial_baud = 115200;
  bool hitl_gps = false;
  double hitl_acc_lpf_hz = 15;
  bool hitl_lockstep = false;
  double hitl_period_ms = 10;
  double sitl_inav_period_ms = 2;
  bool sitl_keep_eeprom = false;
  bool sitl_fresh_each_episode = true;
  double sitl_speed = 1;
  std::string sitl_binary;  // empty: the firmware's environment variable, if set
};

/// Throws ConfigError for a bad [fc] tune.
FcSettings fcSettingsFrom(const Config& c);

/// The [msp] settings as client options.
msp::ClientOptions clientOptionsFrom(const FcSettings& s, const std::atomic<bool>* stop = nullptr);

/// What provisioning matches on an INAV FC to the virtual FC's tune ([fc]).
hil::InavTune inavTuneFrom(const FcSettings& s);

}  // namespace host
