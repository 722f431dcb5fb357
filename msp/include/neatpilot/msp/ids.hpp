// MSP command ids used by neatpilot (Betaflight msp_protocol.h, INAV msp_protocol_v2_inav.h).
#pragma once

#include <cstdint>
#include <string_view>

namespace msp::id {

inline constexpr std::uint16_t kApiVersion = 1;
inline constexpr std::uint16_t kFcVariant = 2;
inline constexpr std::uint16_t kFcVersion = 3;
inline constexpr std::uint16_t kBoardInfo = 4;
inline constexpr std::uint16_t kBuildInfo = 5;
inline constexpr std::uint16_t kModeRanges = 34;
inline constexpr std::uint16_t kSetModeRange = 35;
inline constexpr std::uint16_t kFeatureConfig = 36;
inline constexpr std::uint16_t kSetFeatureConfig = 37;
inline constexpr std::uint16_t kRxMap = 64;
inline constexpr std::uint16_t kReboot = 68;
inline constexpr std::uint16_t kPidAdvanced = 94;
inline constexpr std::uint16_t kSetPidAdvanced = 95;
inline constexpr std::uint16_t kSetArmingDisabled = 99;
inline constexpr std::uint16_t kStatus = 101;
inline constexpr std::uint16_t kRawImu = 102;
inline constexpr std::uint16_t kMotor = 104;
inline constexpr std::uint16_t kRc = 105;
inline constexpr std::uint16_t kAttitude = 108;
inline constexpr std::uint16_t kAltitude = 109;
inline constexpr std::uint16_t kPid = 112;
inline constexpr std::uint16_t kBoxNames = 116;
inline constexpr std::uint16_t kBoxIds = 119;
inline constexpr std::uint16_t kStatusEx = 150;
inline constexpr std::uint16_t kSetRawRc = 200;
inline constexpr std::uint16_t kAccCalibration = 205;
inline constexpr std::uint16_t kSetMotor = 214;
inline constexpr std::uint16_t kEepromWrite = 250;
inline constexpr std::uint16_t kCommonSetting = 0x1003;        // MSP2_COMMON_SETTING (read by name)
inline constexpr std::uint16_t kCommonSetSetting = 0x1004;     // MSP2_COMMON_SET_SETTING
inline constexpr std::uint16_t kCommonMotorMixer = 0x1005;     // MSP2_COMMON_MOTOR_MIXER
inline constexpr std::uint16_t kCommonSetMotorMixer = 0x1006;  // MSP2_COMMON_SET_MOTOR_MIXER
inline constexpr std::uint16_t kInavStatus = 0x2000;           // MSP2_INAV_STATUS
inline constexpr std::uint16_t kInavMixer = 0x2010;            // MSP2_INAV_MIXER (platform)
inline constexpr std::uint16_t kInavSetMixer = 0x2011;         // MSP2_INAV_SET_MIXER
inline constexpr std::uint16_t kInavSimulator = 0x201F;        // MSP_SIMULATOR (INAV HITL)
inline constexpr std::uint16_t kSendDshotCommand = 0x3003;     // MSP2_SEND_DSHOT_COMMAND

/// Short name for logs and error messages ("MSP_STATUS"), or "MSP_<id>" when unknown.
std::string_view name(std::uint16_t cmd);

}  // namespace msp::id
