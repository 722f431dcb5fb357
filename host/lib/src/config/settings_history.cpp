#include "neatpilot/host/config/settings_history.hpp"

#include <array>
#include <string_view>
#include <utility>

namespace host {
namespace {

// key, value of every recorded flight before the key existed
constexpr std::array<std::pair<std::string_view, std::string_view>, 19> kBeforeTheSetting{{
    // angle mode's stick feedforward and the rate PID's F leaving angle mode (Betaflight 4.5)
    {"fc.level_f", "0"},
    {"fc.angle_rate_feedforward", "true"},
    // the virtual FC had Betaflight's angle mode only
    {"fc.model", "betaflight"},
    // Betaflight 2025.12's rate loop: D-max, TPA, I-term relax, anti-gravity, throttle boost and
    // the gyro's and D term's low-passes (the virtual FC had D 40 / 46 and one D-term PT1)
    {"fc.roll_d_max", "0"},
    {"fc.pitch_d_max", "0"},
    {"fc.tpa_rate", "0"},
    {"fc.tpa_low_rate", "0"},
    {"fc.iterm_relax_cutoff_hz", "0"},
    {"fc.anti_gravity_gain", "0"},
    {"fc.throttle_boost", "0"},
    {"fc.throttle_smoothing", "false"},
    {"fc.dterm_lpf_dyn_max_hz", "0"},
    {"fc.dterm_lpf2_hz", "0"},
    {"fc.gyro_lpf_hz", "0"},
    {"fc.gyro_lpf2_hz", "0"},
    {"fc.gyro_lpf_dyn_max_hz", "0"},
    // INAV's rate loop (fc.model = inav flew Betaflight's PID alone)
    {"fc.inav_rate_loop", "false"},
    // INAV's attitude estimate (fc.model = inav kept Betaflight's)
    {"fc.inav_estimator", "false"},
    // INAV's yaw stick curve (fc.model = inav flew Betaflight's on yaw)
    {"fc.inav_yaw_rate_dps", "0"},
}};

}  // namespace

Config configBeforeNewerSettings() {
  Config c;
  for (const auto& [key, value] : kBeforeTheSetting) {
    c.set(key, value, "the value before this setting existed");
  }
  return c;
}

}  // namespace host
