// The virtual FC's flight core: RC input with validity and failsafe, arming with Betaflight's
// preconditions, the attitude estimator, angle or acro setpoints, rate PID and the mixer. Pure:
// no I/O, no clock of its own; the MSP shell (VirtualFc) feeds it and reads it. Its state is one
// plain struct; the receiver, arming and the PID are fc_steps.hpp's functions.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "neatpilot/hil/fc/attitude_estimator.hpp"
#include "neatpilot/hil/fc/fc_config.hpp"
#include "neatpilot/hil/fc/fc_steps.hpp"
#include "neatpilot/hil/fc/flight_math.hpp"
#include "neatpilot/hil/fc/inav_attitude_estimator.hpp"
#include "neatpilot/hil/fc/inav_rate_loop.hpp"
#include "neatpilot/hil/fc/stick_feedforward.hpp"
#include "neatpilot/hil/fc/throttle_effects.hpp"
#include "neatpilot/sim/frames.hpp"

namespace hil {

/// Everything the core remembers between loops, as plain data: `FlightCoreState{}` is power-on
/// (disarmed, calibrating, no RC) but for the arm range, which reset() takes from the config.
struct FlightCoreState {
  RxState rx;
  ArmingState arming;
  int arm_min_us = 1700;
  int arm_max_us = 2100;
  // attitude task: sensor sums since its last run, and what angle mode and arming read
  sim::Vec3 gyro_sum{0, 0, 0};
  sim::Vec3 acc_sum{0, 0, 0};
  int sensor_samples = 0;
  std::uint64_t attitude_updates = 0;
  sim::EulerZyx attitude_euler{};
  std::array<double, 2> attitude_deg{};  // roll, pitch
  double up_z = 1;                       // the world's up axis seen in the body: cos(tilt)
  // setpoints: the rate curve at the RC's rate (cached on its input), smoothed at the loop's
  std::array<double, 3> curve_input{};
  std::array<double, 3> curve_dps{};
  std::array<double, 3> smoothed_setpoint_dps{};
  std::array<double, 3> setpoint_dps{};              // what the rate PID was given in the last loop
  std::array<std::array<double, 3>, 2> level_pt3{};  // roll, pitch: the three stages
  // angle mode's stick feedforward: taken on each new RC frame, smoothed every loop
  std::array<StickFeedforwardAxis, 2> stick_ff{};
  bool rc_frame_new = false;
  double rc_frame_s = -1;       // when the last RC frame came
  double rc_interval_s = 0.01;  // the time between the last two
  double rc_ff_alpha = 1;       // the feedforward's RC PT3, from that interval
  double throttle_alpha = 1;    // the throttle's RC PT3 (fc.throttle_smoothing), from it too
  std::array<double, 3> throttle_pt3{};
  // fc.model = inav: the smoothed tilt target and the level rate's PT1
  std::array<double, 2> inav_target_deg{};
  std::array<double, 2> inav_level_pt1{};
  std::array<sim::Vec3, 2> gyro_lpf{sim::Vec3{0, 0, 0}, sim::Vec3{0, 0, 0}};  // rad/s
  std::array<RatePidAxis, 3> pid{};
  // fc.model = inav's rate loop: its gyro filters, PID and the rate its Kalman is handed
  std::array<InavGyroAxis, 3> inav_gyro{};
  std::array<InavRateAxis, 3> inav_pid{};
  std::array<double, 3> inav_stick_rate_dps{};
  ThrottleEffects throttle_effects;
  MixerInput mixer_in{};
  std::array<double, 4> motors{};
  double last_update_s = 0;
};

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
  int armMinUs() const { return st_.arm_min_us; }
  int armMaxUs() const { return st_.arm_max_us; }
  /// MSP_SET_ARMING_DISABLED: an external blocker (Betaflight's MSP flag, bit 16).
  void setArmingDisabledByMsp(bool disabled) { st_.arming.msp_disabled = disabled; }

  bool armed() const { return st_.arming.armed; }
  std::uint32_t armingDisableFlags() const { return st_.arming.flags; }
  bool rxLost() const { return st_.rx.rx_lost; }
  bool failsafeActive() const { return st_.rx.failsafe_stage2; }
  const std::array<double, 4>& motors() const { return st_.motors; }
  const MixerInput& mixerInput() const { return st_.mixer_in; }
  const sim::Quat& attitude() const {
    return rt_.inav_estimator ? inav_estimator_.attitude() : estimator_.attitude();
  }
  /// Counts attitude updates (at fc.attitude_hz): what derives from attitude() changes only
  /// when this does.
  std::uint64_t attitudeUpdates() const { return st_.attitude_updates; }
  /// attitude() as Euler angles, converted once per attitude update.
  const sim::EulerZyx& attitudeEuler() const { return st_.attitude_euler; }
  /// The held sensor values (body FLU, SI).
  const sim::Vec3& gyro() const { return gyro_radps_; }
  const sim::Vec3& acc() const { return acc_mps2_; }
  /// Channels after failsafe substitution, internal order, microseconds.
  const std::array<double, kChannels>& channels() const { return st_.rx.channels; }
  const FlightCoreState& state() const { return st_; }
  const VirtualFcRuntime& runtime() const { return rt_; }

 private:
  void updateAttitude();
  std::array<double, 3> setpointsDps();
  void betaflightLevelRates(const double (&deflection)[3], std::array<double, 3>& sp);
  double inavLevelRate(std::size_t axis, double deflection);
  double smoothThrottle(double throttle);

  const VirtualFcRuntime& rt_;
  AttitudeEstimator estimator_;
  InavAttitudeEstimator inav_estimator_;  // in estimator_'s place where rt_.inav_estimator
  FlightCoreState st_;
  // the sensors as last set: held across a reset, as the next sample replaces them
  sim::Vec3 gyro_radps_{0, 0, 0};
  sim::Vec3 acc_mps2_{0, 0, 9.80665};
};

}  // namespace hil
