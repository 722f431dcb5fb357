// INAV's HITL over MSP: MSP_SIMULATOR carries the synthetic IMU and baro each period,
// MSP_SET_RAW_RC the sticks, MSP_MOTOR brings the motor outputs back (the MSP_SIMULATOR reply
// holds mixer inputs, not motors). The same code drives a USB board, INAV SITL over TCP, and
// neatpilot's virtual FC (on a pty, over TCP, or in process in lockstep).
#pragma once

#include <functional>
#include <memory>

#include "neatpilot/hil/backends/fc_backend.hpp"
#include "neatpilot/hil/backends/inav_setup.hpp"
#include "neatpilot/hil/backends/inav_units.hpp"
#include "neatpilot/hil/fc/biquad_lowpass.hpp"
#include "neatpilot/msp/client.hpp"

namespace hil {

struct InavHitlOptions {
  bool lockstep = false;
  // neatpilot's virtual FC over a port in lockstep: MSP_REBOOT before each episode, so that it
  // meets an FC fresh from power-on as the in-process loopback does (a real board would drop
  // its USB port; start() refuses anything but the virtual FC)
  bool reboot_each_start = false;
  // INAV SITL: MSP_REBOOT before each episode and a new connection once it is back (the SITL
  // execs itself again), so that no estimator state carries over from the last flight; start()
  // refuses it for any other FC
  bool reboot_sitl_each_start = false;
  double period_s = 0.01;  // 100 Hz: about what an F4 board's serial task serves
  msp::ClientOptions client{};
  int motor_min_us = 1000;  // MSP_MOTOR value of a stopped motor and of full power
  int motor_max_us = 2000;
  bool provision = false;  // set what HITL needs (inav_setup.hpp) over MSP instead of refusing
  double calibration_timeout_s = 15;  // how long to wait for INAV\'s boot calibration
  double reboot_timeout_s = 30;       // how long a provisioned board may take to answer again
  bool send_gps = false;  // a GPS fix from truth in every frame (INAV's GPS modes, on-board pilots)
  // INAV skips its accelerometer low-pass (acc_lpf_hz, a 15 Hz biquad by default) for HITL data,
  // so its attitude estimate and its calibrations (which wait for the spread of those samples
  // to fall below 5 cm/s^2) would see raw sensor noise: real INAV gets it filtered here
  double inav_acc_lpf_hz = 15;
  InavTune tune;  // what --provision matches to the airframe
  // told what provisioning set and saved to the FC's eeprom (the FC keeps it)
  std::function<void(const std::string&)> notice;
};

class InavHitlBackend final : public FcBackend {
 public:
  InavHitlBackend(msp::Transport& transport, InavHitlOptions options);
  ~InavHitlBackend() override;

  std::string describe() const override;
  bool lockstep() const override { return options_.lockstep; }
  double periodS() const override { return options_.period_s; }
  void start() override;
  FcOutput exchange(const FcSensors& sensors) override;
  void sendRc(std::span<const std::uint16_t> aetr) override;
  void stop() noexcept override;
  msp::ClientStats linkStats() const override { return client_.stats(); }
  const std::string& firmware() const { return firmware_; }
  /// An INAV board skips its motor outputs in HITL, but a wrong setting would not: ask anyway.
  bool mayDriveRealMotors() const override;
  bool mayRaiseArmSwitch() override { return arm_gate_open_; }
  std::string armingBlockers() const override;
  /// After start(): the FC is INAV's SITL build (no sensors of its own, no boot calibration).
  bool isSitl() const { return sitl_; }

 private:
  void checkSetup();
  /// After MSP_REBOOT: opens the port again until the FC answers, within reboot_timeout_s.
  /// `why` says what the reboot was for ("set X and saved"), for the errors.
  void awaitReboot(const std::string& why);
  /// reboot_each_start and reboot_sitl_each_start: a fresh FC for the next episode.
  void rebootForEpisode();
  void waitForCalibration();
  void waitForSitlCalibration();
  void pollArming();
  void findModeBoxes();
  /// True when it polled on this exchange.
  bool pollMode();

  msp::Transport& transport_;
  InavHitlOptions options_;
  msp::Client client_;
  std::string firmware_;
  bool hitl_on_ = false;
  // the flight mode, read from MSP2_INAV_STATUS's active-box mask every few exchanges
  int angle_bit_ = -1, failsafe_bit_ = -1;
  int mode_poll_every_ = 1, since_mode_poll_ = 0;
  bool angle_active_ = false, failsafe_active_ = false;
  bool stopped_ = false;
  bool sitl_ = false;
  // before arming: AUX1 held low until the FC's flags say only the switch is missing
  bool arm_gate_open_ = false, armed_seen_ = false;
  int arming_poll_every_ = 1, since_arming_poll_ = 0;
  std::uint32_t blocking_ = 0;  // INAV arming flags that block, as last read
  // INAV keeps its altitude estimate across HITL sessions: after a flight it starts from where
  // the last one ended and takes seconds to come down to its baro. AUX1 also waits for that,
  // for at most kSettleLimitPolls polls (3 s), so that a flight starts from an FC that knows its
  // height. The limit matters: an accelerometer bias holds the estimate off the baro for good
  // (INAV does not calibrate it in HITL), and the wait must end well inside a held start's
  // arming deadline (SessionSpec::max_arming_s).
  static constexpr int kSettleLimitPolls = 30;
  int settle_polls_ = 0;
  double unsettled_altitude_m_ = 0;  // INAV's estimate on the ground, as last read
  IsaPressureTracker pressure_;
  BiquadLowpass3 acc_lpf_;
  bool filter_acc_ = false;
};

}  // namespace hil
