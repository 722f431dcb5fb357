// One interface for every way of reaching a flight controller. The session loop calls it once
// per FC period with the synthetic sensors and gets the motor outputs back.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "neatpilot/hil/fc/rc_channels.hpp"
#include "neatpilot/msp/client.hpp"
#include "neatpilot/sim/airframe/airframe.hpp"
#include "neatpilot/sim/sensors/imu_model.hpp"

namespace hil {

/// The FC could be reached but cannot fly this way; the message says what to change.
class FcNotReady : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What the FC is given each period (all SI, world ENU / body FLU).
struct FcSensors {
  sim::ImuSample imu;
  sim::Quat attitude = sim::Quat::Identity();  // truth, for firmware that takes it
  double altitude_m = 0;
  double battery_v = 16.8;
  sim::Vec3 position_m{0, 0, 0};    // truth, world ENU from home: what a GPS would report
  sim::Vec3 velocity_mps{0, 0, 0};  // truth, world ENU
};

/// What the FC is doing, as far as the backend can tell.
enum class FcMode : std::uint8_t { Unknown, Disarmed, Acro, Angle, Failsafe };

inline const char* fcModeName(FcMode m) {
  switch (m) {
    case FcMode::Disarmed:
      return "disarmed";
    case FcMode::Acro:
      return "acro";
    case FcMode::Angle:
      return "angle";
    case FcMode::Failsafe:
      return "failsafe";
    case FcMode::Unknown:
      break;
  }
  return "unknown";
}

struct FcOutput {
  sim::MotorCommand motors{};  // normalised 0..1
  bool armed = false;
  FcMode mode = FcMode::Unknown;
  // the FC's own estimates, where the backend reads them: attitude in neatpilot's Euler angles
  // (roll right side down +, pitch nose down +), altitude above where it armed
  bool has_attitude_estimate = false;
  double estimate_roll_deg = 0, estimate_pitch_deg = 0;
  bool has_altitude_estimate = false;
  double estimate_altitude_m = 0;
};

/// What the FC computed in its last loop, where a backend can see inside it (the virtual FC):
/// what a flight log records beside the sensors and motors.
struct FcLoopDetail {
  std::array<double, 4> rc_aetr_us{};          // the channels the loop used, after failsafe
  std::array<double, 3> setpoint_dps{};        // the rate PID's setpoints (body FLU)
  double mixer_throttle = 0;                   // 0..1, after the throttle's effects
  std::array<std::array<double, 4>, 3> pid{};  // per axis P, I, D, F, in PID-sum units
  sim::Vec3 gyro_filtered_radps{0, 0, 0};      // after the FC's low-pass filters
};

/// The firmware as a flight log names it: read as the backend connected, or the virtual FC's.
struct FcFirmware {
  std::string revision;  // "Betaflight 2025.12.6 (85f0a2e) SITL": firmware, version, build, target
  std::string board;
  std::vector<std::pair<std::string, std::string>> settings;  // the tune, as a log's header lines
};

class FcBackend {
 public:
  virtual ~FcBackend() = default;
  virtual std::string describe() const = 0;
  /// True when the FC advances exactly one period per exchange (loopback); false when it runs
  /// on its own clock and the session must pace itself (hardware, SITL).
  virtual bool lockstep() const = 0;
  /// The FC period the backend expects exchanges at, in simulated seconds.
  virtual double periodS() const = 0;
  /// For a backend that is not lockstep: simulated seconds per wall second the session must
  /// keep to. 1 for hardware; a SITL whose clock follows our timestamps can run faster.
  virtual double speed() const { return 1.0; }
  /// Connects, checks the FC can do what is needed, enables HITL. Throws with a clear reason.
  virtual void start() = 0;
  virtual FcOutput exchange(const FcSensors& sensors) = 0;
  /// Sticks in transmitter order (AETR), microseconds, AUX1 at index 4.
  virtual void sendRc(std::span<const std::uint16_t> aetr) = 0;
  /// Disarms and leaves HITL. Safe on every exit path: never throws, may be called twice.
  virtual void stop() noexcept = 0;
  virtual msp::ClientStats linkStats() const = 0;
  /// When the FC disarmed by itself during the flight: why, as far as it says; else empty.
  virtual std::string disarmReason() const { return {}; }
  /// Before the FC has armed: whether AUX1 may go high now. An FC that latches its arm switch
  /// when AUX1 rises while something else blocks arming (INAV, Betaflight) must see it low
  /// until nothing else does; the backend says when, from the FC's own flags.
  virtual bool mayRaiseArmSwitch() { return true; }
  /// Exchanges since start() that got no answer in time and reused the last outputs.
  virtual std::uint64_t missedReplies() const { return 0; }
  /// What the FC last said blocks arming, by name (empty when unknown or nothing).
  virtual std::string armingBlockers() const { return {}; }
  /// After start(): the firmware and the tune it reported (empty where it reports none).
  virtual FcFirmware firmwareIdentity() const { return {}; }
  /// After an exchange: what the FC computed in that loop; null where it cannot be seen.
  virtual const FcLoopDetail* loopDetail() { return nullptr; }
  /// After start(): true when arming may spin real motors (a board on the bench), so the user
  /// must confirm the propellers are off.
  virtual bool mayDriveRealMotors() const = 0;
};

}  // namespace hil
