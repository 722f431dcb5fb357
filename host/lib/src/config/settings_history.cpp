#include "neatpilot/host/config/settings_history.hpp"

#include <array>
#include <string_view>
#include <utility>

namespace host {
namespace {

// key, value of every recorded flight before the key existed
constexpr std::array<std::pair<std::string_view, std::string_view>, 3> kBeforeTheSetting{{
    // angle mode's stick feedforward and the rate PID's F leaving angle mode (Betaflight 4.5)
    {"fc.level_f", "0"},
    {"fc.angle_rate_feedforward", "true"},
    // the virtual FC had Betaflight's angle mode only
    {"fc.model", "betaflight"},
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
