// What neatpilot needs of an INAV flight controller before it can fly it in HITL, read over MSP,
// and the provisioning that sets what is missing: sticks over MSP (receiver_type), ARM and ANGLE
// on AUX1, a multirotor platform and a Quad X motor mixer in Betaflight's motor order (a fresh
// INAV eeprom has no mixer, so its motors never spin).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "neatpilot/hil/fc/fc_tune.hpp"
#include "neatpilot/hil/fc/rc_channels.hpp"
#include "neatpilot/msp/client.hpp"
#include "neatpilot/msp/messages.hpp"

namespace hil {

/// Quad X in Betaflight's (and INAV's) order: 1 rear-right, 2 front-right, 3 rear-left,
/// 4 front-left; props in, so 1 and 4 spin clockwise seen from above.
const std::vector<msp::MotorMixRule>& quadXMixer();

/// INAV's angle mode as the virtual FC's INAV model flies it (fc.model = inav), in INAV's
/// settings: provisioning sets them so that the firmware's level loop and stick curve are the
/// ones the pilot was trained on.
struct InavLevelTune {
  int level_p = 20;       // mc_p_level
  int level_lpf_hz = 15;  // mc_i_level: the level loop's PT1
  int rc_expo = 70;       // rc_expo
  int rate_decadps = 20;  // roll_rate and pitch_rate, tens of deg/s: the level rate's bound / 10
  // yaw_rate (tens of deg/s) and rc_yaw_expo: INAV's yaw stick curve; below 0 leaves the FC's
  // (a pilot trained on Betaflight's yaw curve, fc.inav_yaw_rate_dps = 0)
  int yaw_rate_decadps = 20;
  int rc_yaw_expo = 20;
};

/// One integer setting as the FC reported it: its value and width in bytes (value -1: the FC
/// did not say).
struct InavIntSetting {
  const char* name = "";
  int value = -1;
  std::size_t width = 0;
};

/// Tuning that provisioning matches to the airframe (not required to fly, so never refused).
struct InavTune {
  // as INAV's throttle_idle (percent) and max_angle_inclination_rll and _pit (decidegrees;
  // INAV's default is 45 degrees): inavThrottleIdlePct, inavAngleLimitDecideg
  FcTune shared;
  // the GPS feature, without which INAV ignores the fix in HITL frames (hitl.gps)
  bool gps = false;
  // gps_provider = MSP: with a serial protocol and no GPS port (SITL) INAV drops the feature at
  // boot; a board keeps the provider its own GPS needs
  bool gps_provider_msp = false;
  // the level loop, when the pilot flies INAV's angle mode (fc.model = inav)
  std::optional<InavLevelTune> level;
};

/// The level tune's values in the order of InavSetup::level (below 0: any value will do).
std::array<int, 7> levelValues(const InavLevelTune& t);

/// The shared tune in INAV's units.
double inavThrottleIdlePct(const FcTune& t);
int inavAngleLimitDecideg(const FcTune& t);

/// INAV's gps_provider for MSP (UBLOX 0, MSP 1, FAKE 2).
inline constexpr int kInavGpsProviderMsp = 1;

struct InavSetup {
  bool receiver_msp = false;
  bool arm_range = false;
  bool angle_range = false;
  bool multirotor = false;
  bool quad_x_mixer = false;
  std::size_t motors = 0;                                 // what the FC's mixer drives
  double throttle_idle_pct = -1;                          // -1: the FC did not say
  int roll_limit_decideg = -1, pitch_limit_decideg = -1;  // likewise
  std::int64_t features = -1;                             // MSP_FEATURE_CONFIG; -1 unknown
  int gps_provider = -1;                                  // INAV's gps_provider; -1 unknown
  // mc_p_level, mc_i_level, rc_expo, roll_rate, pitch_rate, yaw_rate, rc_yaw_expo
  // (levelValues's order)
  std::array<InavIntSetting, 7> level{{{"mc_p_level"},
                                       {"mc_i_level"},
                                       {"rc_expo"},
                                       {"roll_rate"},
                                       {"pitch_rate"},
                                       {"yaw_rate"},
                                       {"rc_yaw_expo"}}};
  /// The GPS feature on (or unknown), and the MSP provider where the tune asks for it.
  bool gpsReady(const InavTune& t) const;
  bool matches(const InavTune& t) const;
  /// What is missing, by the name a user finds in the configurator; for a pilot of acro mode
  /// an ANGLE range on the arm switch is in the way.
  std::vector<std::string> missing(bool acro = false) const;
};

/// Reads the items over MSP, the level loop's settings too where `with_level` (what a tune with
/// a level asks). Throws msp::ClientError when the FC refuses to tell.
InavSetup readInavSetup(msp::Client& client, bool with_level = false);

/// Sets each missing item and the tune where it differs, and saves to eeprom; returns what it
/// changed. The FC needs a reboot afterwards for the receiver, the mixer and the idle to apply.
std::vector<std::string> provisionInav(msp::Client& client, const InavSetup& have,
                                       const InavTune& tune);

}  // namespace hil
