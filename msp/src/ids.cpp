#include "neatpilot/msp/ids.hpp"

#include <array>
#include <utility>

namespace msp::id {
namespace {

constexpr std::array<std::pair<std::uint16_t, std::string_view>, 35> kNames{{
    {kApiVersion, "MSP_API_VERSION"},
    {kFcVariant, "MSP_FC_VARIANT"},
    {kFcVersion, "MSP_FC_VERSION"},
    {kBoardInfo, "MSP_BOARD_INFO"},
    {kBuildInfo, "MSP_BUILD_INFO"},
    {kModeRanges, "MSP_MODE_RANGES"},
    {kSetModeRange, "MSP_SET_MODE_RANGE"},
    {kFeatureConfig, "MSP_FEATURE_CONFIG"},
    {kSetFeatureConfig, "MSP_SET_FEATURE_CONFIG"},
    {kRxMap, "MSP_RX_MAP"},
    {kReboot, "MSP_REBOOT"},
    {kSetArmingDisabled, "MSP_SET_ARMING_DISABLED"},
    {kStatus, "MSP_STATUS"},
    {kRawImu, "MSP_RAW_IMU"},
    {kMotor, "MSP_MOTOR"},
    {kRc, "MSP_RC"},
    {kAttitude, "MSP_ATTITUDE"},
    {kAltitude, "MSP_ALTITUDE"},
    {kPid, "MSP_PID"},
    {kBoxNames, "MSP_BOXNAMES"},
    {kBoxIds, "MSP_BOXIDS"},
    {kStatusEx, "MSP_STATUS_EX"},
    {kSetRawRc, "MSP_SET_RAW_RC"},
    {kAccCalibration, "MSP_ACC_CALIBRATION"},
    {kSetMotor, "MSP_SET_MOTOR"},
    {kEepromWrite, "MSP_EEPROM_WRITE"},
    {kCommonSetting, "MSP2_COMMON_SETTING"},
    {kCommonSetSetting, "MSP2_COMMON_SET_SETTING"},
    {kInavStatus, "MSP2_INAV_STATUS"},
    {kInavSimulator, "MSP_SIMULATOR"},
    {kCommonMotorMixer, "MSP2_COMMON_MOTOR_MIXER"},
    {kCommonSetMotorMixer, "MSP2_COMMON_SET_MOTOR_MIXER"},
    {kInavMixer, "MSP2_INAV_MIXER"},
    {kInavSetMixer, "MSP2_INAV_SET_MIXER"},
    {kSendDshotCommand, "MSP2_SEND_DSHOT_COMMAND"},
}};

}  // namespace

std::string_view name(std::uint16_t cmd) {
  for (const auto& [id, n] : kNames) {
    if (id == cmd) return n;
  }
  return "MSP_UNKNOWN";
}

}  // namespace msp::id
