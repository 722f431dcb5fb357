// The sources that put an exported network into Betaflight or INAV: a layer over the
// firmware's own receiver. The receiver keeps delivering every channel; while AUX2 is high the
// network's sticks replace roll, pitch, throttle and yaw, one network step per received frame,
// from the firmware's gyro and accelerometer (and in INAV its GPS fix and attitude for the
// position inputs). Failsafe, arming and the angle limit stay the firmware's.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace fwexport {

struct GlueSpec {
  std::string prefix = "np";
  // the pilot's extra inputs after the six IMU axes, by their pilot.extra_inputs names, in order
  std::vector<std::string> extras;
  std::array<double, 3> target_m{0, 0, 0};  // hover target, world ENU (m)
  std::array<double, 3> start_m{0, 0, 0};   // where the episodes start, world ENU (m)
  double pilot_hz = 100;                    // the rate target_integral_body was trained at
  double integral_limit_m_s = 1.0;          // its clamp per axis
};

/// Whether glue exists for this extra input name.
bool glueKnowsExtra(const std::string& name);

/// betaflight_rx_neatpilot.{c,h} and inav_rx_neatpilot.{c,h} in `dir`. Betaflight's has no GPS
/// here, so for a pilot with position inputs its source stops the build with #error.
void writeFirmwareGlue(const std::string& dir, const GlueSpec& spec);

}  // namespace fwexport
