// What every FC a pilot flies must share with the one it was trained on, so that a stick
// position means the same on each: full stick tilts the quad as far, and the armed idle gives the
// same thrust. In the virtual FC's units; each backend converts it into its firmware's (INAV:
// decidegrees and percent of the motor range; Betaflight: whole degrees over MSP).
#pragma once

#include "neatpilot/hil/fc/fc_config.hpp"

namespace hil {

struct FcTune {
  double angle_limit_deg = 60;  // angle mode's full-stick tilt
  double motor_idle = 0.055;    // armed idle, a fraction of the motor range
  bool acro = false;            // flown in acro: no ANGLE range on the arm switch
};

inline FcTune tuneOf(const VirtualFcConfig& c) {
  return {c.angle_limit_deg, c.motor_idle, c.mode == FlightMode::Acro};
}

}  // namespace hil
