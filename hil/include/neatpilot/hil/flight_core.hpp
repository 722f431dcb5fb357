// The virtual FC's flight core: RC input with validity and failsafe, arming with Betaflight's
// preconditions, the attitude estimator, angle or acro setpoints, rate PID and the mixer. Pure:
// no I/O, no clock of its own; the MSP shell (VirtualFc) feeds it and reads it.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "neatpilot/hil/attitude_estimator.hpp"
#include "neatpilot/hil/fc_config.hpp"
#include "neatpilot/hil/flight_math.hpp"
#include "neatpilot/sim/frames.hpp"

namespace hil {

/// Arming-disable bits in Betaflight's numbering, so MSP_STATUS decodes with the usual names.
namespace arming_block {
inline constexpr std::uint32_t kFailsafe = 1u << 1;
inline constexpr std::uint32_t kRxFailsafe = 1u << 2;
inline constexpr std::uint32_t kThrottle = 1u << 7;
inline constexpr std::uint32_t kAngle = 1u << 8;
inline constexpr std::uint32_t kCalibrating = 1u << 12;
inline constexpr std::uint32_t kMsp = 1u << 16;
inline constexpr std::uint32_t kArmSwitch = 1u << 29;
inline constexpr std::uint8_t kFlagCount = 30;
}  // namespace arming_block

/// Channel functions in Betaflight's internal order.
enum Channel : std::size_t { kRoll = 0, kPitch = 1, kYaw = 2, kThrottle = 3, kAux1 = 4 };
inline constexpr std::size_t kChannels = 8;

class FlightCore {
 public:
  explicit FlightCore(const VirtualFcRuntime& runtime);

  /// Back to power-on: disarmed, calibrating, no RC.
  void reset();
  /// One MSP_SET_RAW_RC frame: channels in transmitter order (AETR: roll, pitch, throttle, yaw,
  /// AUX1...). Channels not sent read 0, which is invalid.
  void receiveRc(std::span<const std::uint16_t> raw_aetr, double now_s);
  /// The latest IMU sample (body FLU, SI); held until the next one.
  void setSensors(const sim::Vec3& gyro_radps, const sim::Vec3& acc_mps2);
  /// One loop iteration at `now_s` (seconds since power-on).
  void update(double now_s);
  /// Forced disarm (MSP, leaving HITL); the arm switch must be cycled before arming again.
  void disarm();
  /// The AUX1 range that arms (MSP_SET_MODE_RANGE); starts as the config's.
  void setArmRange(int min_us, int max_us);
  int armMinUs() const { return arm_min_us_; }
  int armMaxUs() const { return arm_max_us_; }
  /// MSP_SET_ARMING_DISABLED: an external blocker (Betaflight's MSP flag, bit 16).
  void setArmingDisabledByMsp(bool disabled) { msp_arming_disabled_ = disabled; }

  bool armed() const { return armed_; }
  std::uint32_t armingDisableFlags() const { return arming_flags_; }
  bool rxLost() const { return rx_lost_; }
  bool failsafeActive() const { return failsafe_stage2_; }
  const std::array<double, 4>& motors() const { return motors_; }
  const MixerInput& mixerInput() const { return mixer_in_; }
  const sim::Quat& attitude() const { return estimator_.attitude(); }
  /// Counts attitude updates (at fc.attitude_hz): what derives from attitude() changes only
  /// when this does.
  std::uint64_t attitudeUpdates() const { return attitude_updates_; }
  /// attitude() as Euler angles, converted once per attitude update.
  const sim::EulerZyx& attitudeEuler() const { return attitude_euler_; }
  /// The held sensor values (body FLU, SI).
  const sim::Vec3& gyro() const { return gyro_radps_; }
  const sim::Vec3& acc() const { return acc_mps2_; }
  /// Channels after failsafe substitution, internal order, microseconds.
  const std::array<double, kChannels>& channels() const { return channels_; }
  const VirtualFcRuntime& runtime() const { return rt_; }

 private:
  void processRc(double now_s);
  void updateArming(double now_s);
  void updateAttitude();
  std::array<double, 3> setpointsDps();

  const VirtualFcRuntime& rt_;
  AttitudeEstimator estimator_;
  // receiver
  std::array<double, kChannels> received_{};  // last frame, internal order
  std::array<double, kChannels> channels_{};  // what the loop uses
  std::array<double, kChannels> last_valid_{};
  std::array<double, kChannels>
      invalid_since_{};  // per channel: when it became invalid (-1 = valid)
  double last_frame_s_ = -1e9;
  double rx_good_since_s_ = -1e9;
  double rx_lost_since_s_ = 0;
  bool rx_lost_ = true;
  bool failsafe_stage2_ = false;
  // arming
  bool armed_ = false;
  bool arm_switch_latched_ = false;
  bool msp_arming_disabled_ = false;
  int arm_min_us_ = 1700;
  int arm_max_us_ = 2100;
  std::uint32_t arming_flags_ = 0;
  // control
  sim::Vec3 gyro_radps_{0, 0, 0};
  sim::Vec3 acc_mps2_{0, 0, 9.80665};
  // attitude task: sensor sums since its last run, and what angle mode and arming read
  sim::Vec3 gyro_sum_{0, 0, 0};
  sim::Vec3 acc_sum_{0, 0, 0};
  int sensor_samples_ = 0;
  std::uint64_t attitude_updates_ = 0;
  sim::EulerZyx attitude_euler_{};
  std::array<double, 2> attitude_deg_{};  // roll, pitch
  double up_z_ = 1;                       // the world's up axis seen in the body: cos(tilt)
  // setpoints: the rate curve at the RC's rate (cached on its input), smoothed at the loop's
  std::array<double, 3> curve_input_{};
  std::array<double, 3> curve_dps_{};
  std::array<double, 3> smoothed_setpoint_dps_{};
  std::array<std::array<double, 3>, 2> level_pt3_{};  // roll, pitch: the three stages
  std::array<double, 3> previous_setpoint_{};
  std::array<double, 3> iterm_{};
  std::array<double, 3> dterm_gyro_{};  // low-passed gyro for the D term, deg/s
  MixerInput mixer_in_{};
  std::array<double, 4> motors_{};
  double last_update_s_ = 0;
};

}  // namespace hil
