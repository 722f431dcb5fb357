// Identifies a flight controller over MSP: what `neatpilot fc-info` and `ports --probe` report.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "neatpilot/msp/client.hpp"
#include "neatpilot/msp/fc_flags.hpp"

namespace host {

struct FcInfo {
  std::string address;
  std::string variant;  // "BTFL", "INAV"
  msp::FcFamily family = msp::FcFamily::Unknown;
  std::string firmware_version;
  std::string api_version;
  std::string board_id;
  std::string target;
  std::string board_name;
  std::string manufacturer;
  std::string build;  // date, time and revision, when the FC reports them
  std::vector<std::string> sensors;
  bool armed = false;
  bool hitl_active = false;
  std::vector<std::string> active_modes;
  std::uint32_t arming_disable_raw = 0;
  std::vector<std::string> arming_disable_flags;  // names; empty = nothing blocks arming
  std::uint16_t cycle_time_us = 0;
  std::uint16_t cpu_load_percent = 0;
  bool hitl_capable = false;
  std::string hitl_note;  // what neatpilot can do with this FC
  msp::ClientStats link;
};

/// Asks the FC who it is and what blocks arming. Throws msp::ClientError when it does not answer
/// the identification requests; optional requests that fail are left empty.
FcInfo queryFcInfo(msp::Client& client);

nlohmann::json toJson(const FcInfo& info);
std::string toText(const FcInfo& info);

}  // namespace host
