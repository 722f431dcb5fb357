// The flight core's three decisions as plain state and pure functions, each testable alone: the
// receiver's validity and failsafe, arming, and one axis of the rate PID. FlightCore calls them
// in Betaflight's order each loop; nothing here has a clock or I/O of its own.
#pragma once

#include <array>
#include <cstdint>

#include "neatpilot/hil/fc_config.hpp"

namespace hil {

/// Arming-disable bits in Betaflight's numbering, so MSP_STATUS decodes with the usual names.
namespace arming_block {
inline constexpr std::uint32_t kFailsafe = 1u << 1;
inline constexpr std::uint32_t kRxFailsafe = 1u << 2;
inline constexpr std::uint32_t kThrottle = 1u << 7;
inline constexpr std::uint32_t kAngle = 1u << 8;
inline constexpr std::uint32_t kCalibrating = 1u << 12;
inline constexpr std::uint32_t kMsp = 1u << 16;
inline constexpr std::uint32_t kArmSwitch = 1u << 29;
inline constexpr std::uint8_t kFlagCount = 30;
}  // namespace arming_block

/// Channel functions in Betaflight's internal order.
enum Channel : std::size_t { kRoll = 0, kPitch = 1, kYaw = 2, kThrottle = 3, kAux1 = 4 };
inline constexpr std::size_t kChannels = 8;
using Channels = std::array<double, kChannels>;

/// The receiver as the loop sees it; a default one is the power-on state (no RC yet).
struct RxState {
  Channels received{};                                                // last frame, internal order
  Channels channels{1500, 1500, 1500, 1000, 1000, 1000, 1000, 1000};  // what the loop uses
  Channels last_valid{1500, 1500, 1500, 1000, 1000, 1000, 1000, 1000};
  Channels invalid_since{-1, -1, -1, -1, -1, -1, -1, -1};  // when each became invalid (-1 valid)
  double last_frame_s = -1e9;
  double rx_good_since_s = -1e9;
  double rx_lost_since_s = 0;
  bool rx_lost = true;
  bool failsafe_stage2 = false;
};

/// Stores one MSP_SET_RAW_RC frame (AETR transmitter order; channels not sent read 0, invalid).
void receiveRcFrame(RxState& rx, const std::uint16_t* raw_aetr, std::size_t count, double now_s);

/// Validity and failsafe at `now_s`: an invalid channel holds its last value for invalid_hold_s,
/// then takes its failsafe value (sticks centred, throttle low, AUX held); no frame for
/// rx_loss_s loses the link. Returns true when stage 2 (drop) begins now while `armed`: the
/// caller disarms.
bool updateRx(const VirtualFcConfig& c, RxState& rx, bool armed, double now_s);

struct ArmingState {
  bool armed = false;
  bool switch_latched = false;  // raised while blocked, or force-disarmed: must be cycled
  bool msp_disabled = false;    // MSP_SET_ARMING_DISABLED
  std::uint32_t flags = arming_block::kCalibrating | arming_block::kRxFailsafe;
};

/// What blocks arming now (without the switch's own flag).
std::uint32_t armingBlockers(const VirtualFcConfig& c, const RxState& rx, const ArmingState& a,
                             double up_z, double small_angle_cos, double now_s);

/// The arm switch against the blockers: arms on a clean rise, disarms when lowered, latches
/// when raised while blocked. Returns true when `armed` changed (the caller clears the I term).
bool updateArmSwitch(ArmingState& a, std::uint32_t blockers, bool switch_high);

struct RatePidAxis {
  double iterm = 0;
  double dterm_gyro_dps = 0;  // the low-passed gyro the D term differentiates
  double previous_setpoint_dps = 0;
};

/// One axis of the rate PID at the loop rate: P on the error, I only while `integrate` (else
/// reset), D on the low-passed measurement, F on the setpoint's change; the sum clamped to
/// +-sum_limit. Betaflight's scaled gains; the result is in its PID-sum units.
double ratePidStep(const AxisCoefficients& k, RatePidAxis& s, double setpoint_dps, double gyro_dps,
                   bool integrate, const VirtualFcRuntime& rt, double sum_limit);

}  // namespace hil
