// The SITL binary a test names in the environment, read once per process and then removed from
// the environment, so that a neatpilot the test runs does not start a SITL of its own.
#pragma once

#include <cstdlib>
#include <string>

namespace nptest {

inline std::string takeSitlBinary(const char* variable) {
  static const std::string betaflight = [] {
    const char* v = std::getenv("NEATPILOT_BETAFLIGHT_SITL");
    return std::string(v ? v : "");
  }();
  static const std::string inav = [] {
    const char* v = std::getenv("NEATPILOT_INAV_SITL");
    return std::string(v ? v : "");
  }();
  ::unsetenv("NEATPILOT_BETAFLIGHT_SITL");
  ::unsetenv("NEATPILOT_INAV_SITL");
  return std::string(variable) == "NEATPILOT_BETAFLIGHT_SITL" ? betaflight : inav;
}

}  // namespace nptest
