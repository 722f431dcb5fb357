// A pilot that runs inside the flight controller (an exported network compiled into it): it
// reads the IMU in the firmware units of INAV's MSP_SIMULATOR frame, and optionally what the
// FC knows from its GPS, and sets the four sticks.
#pragma once

#include <cstdint>
#include <span>

#include "neatpilot/hil/pilots/pilot_inputs.hpp"
#include "neatpilot/sim/frames.hpp"

namespace hil {

class OnboardPilot {
 public:
  virtual ~OnboardPilot() = default;
  virtual void reset() = 0;
  /// in: acc x, y, z in milli-g, gyro x, y, z in deg/s * 16, then the extras() in order, in
  /// firmware units (assembleFirmwareExtras) from the frame's GPS fix and the FC's attitude.
  /// rc_us: throttle, yaw, pitch, roll.
  virtual void step(const std::int16_t* in, std::int16_t* rc_us) = 0;
  virtual std::span<const ExtraInput> extras() const { return {}; }
  /// The hover target relative to home, world ENU (for TargetBody).
  virtual sim::Vec3 target_m() const { return sim::Vec3::Zero(); }
};

}  // namespace hil
