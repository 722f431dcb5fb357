// What neatpilot needs of an INAV flight controller before it can fly it in HITL, read over MSP,
// and the provisioning that sets what is missing: sticks over MSP (receiver_type), ARM and ANGLE
// on AUX1, a multirotor platform and a Quad X motor mixer in Betaflight's motor order (a fresh
// INAV eeprom has no mixer, so its motors never spin).
#pragma once

#include <string>
#include <vector>

#include "neatpilot/msp/client.hpp"
#include "neatpilot/msp/messages.hpp"

namespace hil {

/// AUX1 range that arms (and selects angle mode): neatpilot sends 2000 us to arm, 1000 us not.
inline constexpr int kArmRangeMinUs = 1700, kArmRangeMaxUs = 2100;

/// Quad X in Betaflight's (and INAV's) order: 1 rear-right, 2 front-right, 3 rear-left,
/// 4 front-left; props in, so 1 and 4 spin clockwise seen from above.
const std::vector<msp::MotorMixRule>& quadXMixer();

struct InavSetup {
  bool receiver_msp = false;
  bool arm_range = false;
  bool angle_range = false;
  bool multirotor = false;
  bool quad_x_mixer = false;
  std::size_t motors = 0;  // what the FC's mixer drives
  /// What is missing, by the name a user finds in the configurator.
  std::vector<std::string> missing() const;
};

/// Reads the items over MSP. Throws msp::ClientError when the FC refuses to tell.
InavSetup readInavSetup(msp::Client& client);

/// Sets each missing item and saves to eeprom; returns what it changed. The FC needs a reboot
/// afterwards for the receiver and the mixer to take effect.
std::vector<std::string> provisionInav(msp::Client& client, const InavSetup& have);

}  // namespace hil
