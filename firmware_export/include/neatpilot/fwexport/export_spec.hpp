// What an export needs besides the network: how firmware units become network inputs and how
// outputs become RC microseconds. Filled from a pilot file by host/; kept free of host types.
#pragma once

#include <string>
#include <vector>

namespace fwexport {

struct InputSpec {
  std::string name;          // "acc_x", ...
  std::string unit;          // the firmware unit of the raw int16 value, e.g. "milli-g"
  double si_per_unit = 1.0;  // SI value of one raw unit (m/s^2 per milli-g, ...)
  double net_scale = 1.0;    // network input per SI unit (the pilot's input scaling)
};

struct ExportSpec {
  std::string prefix = "np";  // C identifier prefix
  std::vector<InputSpec> inputs;
  double rc_min_us = 1000, rc_max_us = 2000;
  // the yaw stick stays at the range's centre (the FC holds the heading); the network's yaw
  // output is left unused
  bool yaw_centred = false;
};

/// The six IMU axes in the units of INAV's MSP_SIMULATOR frame (specific force in milli-g,
/// body rates in deg/s * 16), with the pilot's scales.
std::vector<InputSpec> imuInputs(double acc_scale, double gyro_scale);

}  // namespace fwexport
