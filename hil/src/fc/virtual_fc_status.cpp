// The virtual FC's MSP handlers: status, flight modes and arming.
#include <cmath>
#include <utility>

#include "neatpilot/hil/fc/virtual_fc.hpp"
#include "neatpilot/msp/fc_flags.hpp"

namespace hil {
namespace {

constexpr std::uint8_t kBoxArm = 0, kBoxAngle = 1, kBoxFailsafe = 27;  // permanent box ids
constexpr std::array<std::uint8_t, 3> kBoxIds{kBoxArm, kBoxAngle, kBoxFailsafe};
constexpr std::size_t kModeRangeSlots = 20;

// Betaflight blockers onto INAV's armingFlags bits, for MSP2_INAV_STATUS
constexpr std::pair<std::uint32_t, std::uint32_t> kInavBlockers[] = {
    {arming_block::kFailsafe, 1u << 7},     // FAILSAFE_SYSTEM
    {arming_block::kAngle, 1u << 8},        // NOT_LEVEL
    {arming_block::kCalibrating, 1u << 9},  // SENSORS_CALIBRATING
    {arming_block::kArmSwitch, 1u << 14},   // ARM_SWITCH
    {arming_block::kRxFailsafe, 1u << 18},  // RC_LINK
    {arming_block::kThrottle, 1u << 19},    // THROTTLE
    {arming_block::kMsp, 1u << 26},         // INVALID_SETTING: the nearest INAV has
};

}  // namespace

msp::StatusFields VirtualFc::statusFields() const {
  msp::StatusFields s;
  s.cycle_time_us = static_cast<std::uint16_t>(std::lround(rt_.dt_s * 1e6));
  s.sensors = (1u << 0) | (1u << 1) | (1u << 5);  // acc, baro, gyro
  std::uint32_t modes = 0;
  if (core_.armed()) modes |= 1u << 0;
  if (rt_.config.mode == FlightMode::Angle) modes |= 1u << 1;
  if (core_.failsafeActive()) modes |= 1u << 2;
  s.mode_flags = modes;
  s.has_arming_flags = true;
  s.cpu_load_percent = 0;
  s.pid_profile_count = 1;
  s.arming_disable_flag_count = arming_block::kFlagCount;
  s.arming_disable_flags = core_.armingDisableFlags();
  s.rate_profile_count = 1;
  s.battery_profile_count = 1;
  return s;
}

std::uint32_t VirtualFc::inavArmingFlags() const {
  std::uint32_t flags = 0;
  if (core_.armed()) flags |= msp::kInavArmed | (1u << 3);  // ARMED, WAS_EVER_ARMED
  if (hitl_) flags |= msp::kInavSimulatorModeHitl;
  for (const auto& [bf, inav] : kInavBlockers) {
    if (core_.armingDisableFlags() & bf) flags |= inav;
  }
  return flags;
}

MspResult VirtualFc::status(const msp::FrameView&, msp::Writer& w) {
  msp::Status{statusFields()}.encode(w);
  return MspResult::Ack;
}

MspResult VirtualFc::statusEx(const msp::FrameView&, msp::Writer& w) {
  msp::StatusEx{statusFields()}.encode(w);
  return MspResult::Ack;
}

MspResult VirtualFc::inavStatus(const msp::FrameView&, msp::Writer& w) {
  msp::InavStatus s;
  s.cycle_time_us = static_cast<std::uint16_t>(std::lround(rt_.dt_s * 1e6));
  s.sensors = (1u << 0) | (1u << 1);
  s.arming_flags = inavArmingFlags();
  s.encode(w);
  // the active-box mask written in place: backends poll this in the closed loop, which
  // allocates nothing
  w.u8(static_cast<std::uint8_t>(statusFields().mode_flags & 0xFF));
  for (int i = 1; i < 8; ++i) w.u8(0);
  return MspResult::Ack;
}

MspResult VirtualFc::boxIds(const msp::FrameView&, msp::Writer& w) {
  msp::BoxIds{{kBoxIds.begin(), kBoxIds.end()}}.encode(w);
  return MspResult::Ack;
}

MspResult VirtualFc::boxNames(const msp::FrameView&, msp::Writer& w) {
  msp::BoxNames{{"ARM", "ANGLE", "FAILSAFE"}}.encode(w);
  return MspResult::Ack;
}

MspResult VirtualFc::modeRanges(const msp::FrameView&, msp::Writer& w) {
  msp::ModeRanges m;
  m.ranges.resize(kModeRangeSlots);
  if (arm_min_us_ < arm_max_us_) {
    const auto start = msp::modeRangeStepFromUs(arm_min_us_);
    const auto end = msp::modeRangeStepFromUs(arm_max_us_);
    m.ranges[0] = {kBoxArm, 0, start, end};
    // configured for angle mode, this FC is in it whenever it is armed: as an INAV board with
    // ANGLE on the arming range
    if (rt_.config.mode == FlightMode::Angle) m.ranges[1] = {kBoxAngle, 0, start, end};
  }
  m.encode(w);
  return MspResult::Ack;
}

MspResult VirtualFc::setModeRange(const msp::FrameView& req, msp::Writer&) {
  const auto m = msp::SetModeRange::decode(req.payload);
  if (!m || m->slot >= kModeRangeSlots) return MspResult::Error;
  // only ARM on AUX1 drives this FC; other ranges are accepted and have no effect
  if (m->range.permanent_id == kBoxArm && m->range.aux_index == 0 && m->range.enabled()) {
    arm_min_us_ = msp::modeRangeUsFromStep(m->range.start_step);
    arm_max_us_ = msp::modeRangeUsFromStep(m->range.end_step);
    core_.setArmRange(arm_min_us_, arm_max_us_);
  }
  return MspResult::Ack;
}

MspResult VirtualFc::setArmingDisabled(const msp::FrameView& req, msp::Writer&) {
  const auto m = msp::SetArmingDisabled::decode(req.payload);
  if (!m) return MspResult::Error;
  core_.setArmingDisabledByMsp(m->disable);
  if (m->disable && core_.armed()) core_.disarm();
  return MspResult::Ack;
}

}  // namespace hil
