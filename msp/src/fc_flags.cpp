#include "neatpilot/msp/fc_flags.hpp"

#include <array>

namespace msp {
namespace {

// Betaflight master (runtime_config.h), bit 0 upwards; bit 29 ARM_SWITCH is handled apart
constexpr std::array<std::string_view, 29> kBetaflightDisable{"NO_GYRO",
                                                              "FAILSAFE",
                                                              "RX_FAILSAFE",
                                                              "NOT_DISARMED",
                                                              "BOXFAILSAFE",
                                                              "RUNAWAY_TAKEOFF",
                                                              "CRASH_DETECTED",
                                                              "THROTTLE",
                                                              "ANGLE",
                                                              "BOOT_GRACE_TIME",
                                                              "NOPREARM",
                                                              "LOAD",
                                                              "CALIBRATING",
                                                              "CLI",
                                                              "CMS_MENU",
                                                              "BST",
                                                              "MSP",
                                                              "PARALYZE",
                                                              "GPS",
                                                              "RESC",
                                                              "DSHOT_TELEM",
                                                              "REBOOT_REQUIRED",
                                                              "DSHOT_BITBANG",
                                                              "ACC_CALIBRATION",
                                                              "MOTOR_PROTOCOL",
                                                              "CRASHFLIP",
                                                              "ALTHOLD",
                                                              "POSHOLD",
                                                              "AUTOPILOT"};

struct NamedBit {
  std::uint32_t bit;
  std::string_view name;
  bool blocks_arming;
};

// INAV armingFlag_e (fc/runtime_config.h)
constexpr std::array<NamedBit, 29> kInavFlags{{
    {2, "ARMED", false},
    {3, "WAS_EVER_ARMED", false},
    {4, "SIMULATOR_MODE_HITL", false},
    {5, "SIMULATOR_MODE_SITL", false},
    {6, "GEOZONE", true},
    {7, "FAILSAFE_SYSTEM", true},
    {8, "NOT_LEVEL", true},
    {9, "SENSORS_CALIBRATING", true},
    {10, "SYSTEM_OVERLOADED", true},
    {11, "NAVIGATION_UNSAFE", true},
    {12, "COMPASS_NOT_CALIBRATED", true},
    {13, "ACCELEROMETER_NOT_CALIBRATED", true},
    {14, "ARM_SWITCH", true},
    {15, "HARDWARE_FAILURE", true},
    {16, "BOXFAILSAFE", true},
    {17, "BOXKILLSWITCH", true},
    {18, "RC_LINK", true},
    {19, "THROTTLE", true},
    {20, "CLI", true},
    {21, "CMS_MENU", true},
    {22, "OSD_MENU", true},
    {23, "ROLLPITCH_NOT_CENTERED", true},
    {24, "SERVO_AUTOTRIM", true},
    {25, "OOM", true},
    {26, "INVALID_SETTING", true},
    {27, "PWM_OUTPUT_ERROR", true},
    {28, "NO_PREARM", true},
    {29, "DSHOT_BEEPER", true},
    {30, "LANDING_DETECTED", true},
}};

constexpr std::array<std::string_view, 7> kBetaflightSensors{
    "ACC", "BARO", "MAG", "GPS", "RANGEFINDER", "GYRO", "OPTICALFLOW"};
constexpr std::array<std::string_view, 8> kInavSensors{"ACC",         "BARO",   "MAG",   "GPS",
                                                       "RANGEFINDER", "OPFLOW", "PITOT", "TEMP"};

std::string unknownBit(std::uint32_t bit) {
  return "BIT" + std::to_string(bit);
}

}  // namespace

FcFamily familyFromVariant(std::string_view variant) {
  if (variant == "BTFL") return FcFamily::Betaflight;
  if (variant == "INAV") return FcFamily::Inav;
  if (variant == "NPVF") return FcFamily::NeatpilotVirtual;
  return FcFamily::Unknown;
}

std::string_view familyName(FcFamily family) {
  switch (family) {
    case FcFamily::Betaflight:
      return "Betaflight";
    case FcFamily::Inav:
      return "INAV";
    case FcFamily::NeatpilotVirtual:
      return "neatpilot virtual FC";
    case FcFamily::Unknown:
      break;
  }
  return "unknown";
}

std::vector<std::string> betaflightArmingDisableNames(std::uint32_t flags,
                                                      std::uint8_t flag_count) {
  std::vector<std::string> names;
  const std::uint32_t arm_switch_bit = flag_count > 0 ? flag_count - 1u : 29u;
  for (std::uint32_t bit = 0; bit < 32; ++bit) {
    if (!(flags & (1u << bit))) continue;
    if (bit == arm_switch_bit) {
      names.emplace_back("ARM_SWITCH");
    } else if (bit < arm_switch_bit && bit < kBetaflightDisable.size()) {
      names.emplace_back(kBetaflightDisable[bit]);
    } else {
      names.push_back(unknownBit(bit));
    }
  }
  return names;
}

std::vector<std::string> inavArmingFlagNames(std::uint32_t flags) {
  std::vector<std::string> names;
  for (std::uint32_t bit = 0; bit < 32; ++bit) {
    if (!(flags & (1u << bit))) continue;
    bool known = false;
    for (const auto& f : kInavFlags) {
      if (f.bit == bit) {
        names.emplace_back(f.name);
        known = true;
      }
    }
    if (!known) names.push_back(unknownBit(bit));
  }
  return names;
}

std::uint32_t inavArmingBlockers(std::uint32_t flags) {
  std::uint32_t mask = 0;
  for (const auto& f : kInavFlags) {
    if (f.blocks_arming) mask |= 1u << f.bit;
  }
  return flags & mask;
}

std::vector<std::string> sensorNames(FcFamily family, std::uint16_t sensors) {
  std::vector<std::string> names;
  const auto* table = family == FcFamily::Inav ? kInavSensors.data() : kBetaflightSensors.data();
  const std::size_t n = family == FcFamily::Inav ? kInavSensors.size() : kBetaflightSensors.size();
  for (std::size_t bit = 0; bit < 16; ++bit) {
    if (!(sensors & (1u << bit))) continue;
    if (bit < n) {
      names.emplace_back(table[bit]);
    } else if (family == FcFamily::Inav && bit == 15) {
      names.emplace_back("HARDWARE_FAILURE");
    } else {
      names.push_back(unknownBit(static_cast<std::uint32_t>(bit)));
    }
  }
  return names;
}

}  // namespace msp
