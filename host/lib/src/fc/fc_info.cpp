#include "neatpilot/host/fc/fc_info.hpp"

#include <algorithm>
#include <sstream>

#include "neatpilot/msp/messages.hpp"

namespace host {
namespace {

// a request the FC may not know: an error reply or a timeout leaves the field empty
template <class Msg>
std::optional<Msg> tryGet(msp::Client& client) {
  try {
    return client.get<Msg>();
  } catch (const msp::ClientError&) {
    return std::nullopt;
  }
}

std::vector<std::string> modeNames(const std::vector<std::string>& box_names, std::uint64_t bits) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < box_names.size() && i < 64; ++i) {
    if (bits & (std::uint64_t{1} << i)) out.push_back(box_names[i]);
  }
  return out;
}

void assessHitl(FcInfo& info, const msp::FcVersion& version) {
  switch (info.family) {
    case msp::FcFamily::Inav:
      info.hitl_capable = version.major >= 6;
      info.hitl_note = info.hitl_capable ? "INAV HITL (MSP_SIMULATOR): use --fc " + info.address
                                         : "INAV " + info.firmware_version +
                                               " predates MSP_SIMULATOR: update to INAV 6 or later";
      return;
    case msp::FcFamily::Betaflight:
      info.hitl_capable = false;
      info.hitl_note =
          info.target == "SITL"
              ? "Betaflight SITL: fly it with --fc betaflight-sitl (synthetic IMU over UDP)"
              : "Betaflight boards take no synthetic IMU: flash INAV for HITL, or use "
                "--fc betaflight-sitl or --fc loopback";
      return;
    case msp::FcFamily::NeatpilotVirtual:
      info.hitl_capable = true;
      info.hitl_note =
          "neatpilot's virtual FC, which takes HITL as INAV does: use --fc " + info.address;
      return;
    case msp::FcFamily::Unknown:
      info.hitl_note = "unknown firmware '" + info.variant +
                       "': neatpilot drives INAV (HITL) and Betaflight SITL";
      return;
  }
}

std::string joined(const std::vector<std::string>& v, const char* empty) {
  if (v.empty()) return empty;
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : " ") + x;
  return s;
}

}  // namespace

FcInfo queryFcInfo(msp::Client& client) {
  FcInfo info;
  info.address = client.transport().describe();
  const auto api = client.get<msp::ApiVersion>();
  info.api_version = std::to_string(api.major) + "." + std::to_string(api.minor);
  info.variant = client.get<msp::FcVariant>().code;
  info.family = msp::familyFromVariant(info.variant);
  const auto version = client.get<msp::FcVersion>();
  info.firmware_version = version.toString();
  if (const auto board = tryGet<msp::BoardInfo>(client)) {
    info.board_id = board->board_id;
    info.target = board->target_name;
    info.board_name = board->board_name;
    info.manufacturer = board->manufacturer_id;
  }
  if (const auto build = tryGet<msp::BuildInfo>(client)) {
    info.build = build->date + " " + build->time + " " + build->git_revision;
  }
  std::vector<std::string> box_names;
  if (const auto names = tryGet<msp::BoxNames>(client)) box_names = names->names;

  if (info.family == msp::FcFamily::Inav) {
    // INAV's MSP_STATUS has no arming flags; MSP2_INAV_STATUS carries all 32 bits
    if (const auto s = tryGet<msp::InavStatus>(client)) {
      info.cycle_time_us = s->cycle_time_us;
      info.cpu_load_percent = s->cpu_load_percent;
      info.sensors = msp::sensorNames(info.family, s->sensors);
      info.armed = (s->arming_flags & msp::kInavArmed) != 0;
      info.hitl_active = (s->arming_flags & msp::kInavSimulatorModeHitl) != 0;
      info.arming_disable_raw = msp::inavArmingBlockers(s->arming_flags);
      info.arming_disable_flags = msp::inavArmingFlagNames(info.arming_disable_raw);
      std::uint64_t bits = 0;
      for (std::size_t i = 0; i < s->box_mode_bytes.size() && i < 8; ++i) {
        bits |= std::uint64_t{s->box_mode_bytes[i]} << (8 * i);
      }
      info.active_modes = modeNames(box_names, bits);
    }
  } else if (const auto s = tryGet<msp::Status>(client)) {
    if (info.family == msp::FcFamily::NeatpilotVirtual) {
      // it speaks INAV's HITL too: its INAV status says whether HITL is on
      if (const auto inav = tryGet<msp::InavStatus>(client)) {
        info.hitl_active = (inav->arming_flags & msp::kInavSimulatorModeHitl) != 0;
      }
    }
    info.cycle_time_us = s->cycle_time_us;
    info.cpu_load_percent = s->cpu_load_percent;
    info.sensors = msp::sensorNames(info.family, s->sensors);
    info.active_modes = modeNames(box_names, s->mode_flags);
    // Betaflight lists ARM first among the boxes
    info.armed = box_names.empty() ? (s->mode_flags & 1u) != 0
                                   : std::find(info.active_modes.begin(), info.active_modes.end(),
                                               "ARM") != info.active_modes.end();
    info.arming_disable_raw = s->arming_disable_flags;
    info.arming_disable_flags =
        msp::betaflightArmingDisableNames(s->arming_disable_flags, s->arming_disable_flag_count);
  }
  assessHitl(info, version);
  info.link = client.stats();
  return info;
}

nlohmann::json toJson(const FcInfo& i) {
  return {
      {"address", i.address},
      {"variant", i.variant},
      {"firmware", std::string(msp::familyName(i.family))},
      {"version", i.firmware_version},
      {"api_version", i.api_version},
      {"board_id", i.board_id},
      {"target", i.target},
      {"board_name", i.board_name},
      {"manufacturer", i.manufacturer},
      {"build", i.build},
      {"sensors", i.sensors},
      {"armed", i.armed},
      {"hitl_active", i.hitl_active},
      {"active_modes", i.active_modes},
      {"arming_disable_flags", i.arming_disable_flags},
      {"arming_disable_raw", i.arming_disable_raw},
      {"cycle_time_us", i.cycle_time_us},
      {"cpu_load_percent", i.cpu_load_percent},
      {"hitl_capable", i.hitl_capable},
      {"hitl_note", i.hitl_note},
      {"link",
       {{"requests", i.link.requests},
        {"replies", i.link.replies},
        {"timeouts", i.link.timeouts},
        {"error_replies", i.link.error_replies},
        {"rtt_min_ms", i.link.rtt_min_ms},
        {"rtt_median_ms", i.link.rtt_median_ms},
        {"rtt_max_ms", i.link.rtt_max_ms}}},
  };
}

std::string toText(const FcInfo& i) {
  std::ostringstream o;
  o << "address        " << i.address << "\n"
    << "firmware       " << msp::familyName(i.family) << " " << i.firmware_version << " ("
    << i.variant << ", MSP API " << i.api_version << ")\n"
    << "board          " << i.board_id << " target " << i.target;
  if (!i.board_name.empty()) o << ", " << i.board_name;
  if (!i.manufacturer.empty()) o << " by " << i.manufacturer;
  o << "\n";
  if (!i.build.empty()) o << "build          " << i.build << "\n";
  o << "sensors        " << joined(i.sensors, "none") << "\n"
    << "state          " << (i.armed ? "ARMED" : "disarmed")
    << (i.hitl_active ? ", HITL active" : "") << ", cycle " << i.cycle_time_us << " us, load "
    << i.cpu_load_percent << " %\n"
    << "active modes   " << joined(i.active_modes, "none") << "\n"
    << "arming blocked " << joined(i.arming_disable_flags, "no (ready to arm)") << "\n"
    << "neatpilot      " << i.hitl_note << "\n";
  o.setf(std::ios::fixed);
  o.precision(2);
  o << "round trip     median " << i.link.rtt_median_ms << " ms, min " << i.link.rtt_min_ms
    << " ms, max " << i.link.rtt_max_ms << " ms over " << i.link.replies << " replies";
  if (i.link.timeouts) o << ", " << i.link.timeouts << " timeouts";
  o << "\n";
  return o.str();
}

}  // namespace host
