// Names for the bit fields flight controllers report: arming-disable flags and sensors.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace msp {

enum class FcFamily : std::uint8_t { Unknown, Betaflight, Inav, NeatpilotVirtual };

/// From MSP_FC_VARIANT: "BTFL" is Betaflight, "INAV" is INAV, "NPVF" neatpilot's virtual FC.
FcFamily familyFromVariant(std::string_view variant);
std::string_view familyName(FcFamily family);

/// Betaflight's arming-disable flags (MSP_STATUS), named as in its armingDisableFlags_e without
/// the ARMING_DISABLED_ prefix. `flag_count` is the count the FC sends with the flags: its last
/// bit is always ARM_SWITCH, which keeps older firmware (4.5: 26 flags) named right.
std::vector<std::string> betaflightArmingDisableNames(std::uint32_t flags, std::uint8_t flag_count);

/// INAV's armingFlags word (MSP2_INAV_STATUS): state bits (ARMED, SIMULATOR_MODE_HITL, ...) and
/// blockers, named as in its armingFlag_e without the ARMING_DISABLED_ prefix.
std::vector<std::string> inavArmingFlagNames(std::uint32_t flags);
/// Only the bits that block arming.
std::uint32_t inavArmingBlockers(std::uint32_t flags);
inline constexpr std::uint32_t kInavArmed = 1u << 2;
inline constexpr std::uint32_t kInavSimulatorModeHitl = 1u << 4;

/// Sensor presence bits of MSP_STATUS / MSP2_INAV_STATUS.
std::vector<std::string> sensorNames(FcFamily family, std::uint16_t sensors);

}  // namespace msp
