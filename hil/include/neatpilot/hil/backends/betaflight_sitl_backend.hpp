// Betaflight SITL as a real-firmware peer: the firmware built for Linux, fed over its UDP
// simulator ports (fdm in on 9003, motors out on 9002, RC in on 9004) with MSP over TCP 5761 for
// status and set-up. SITL answers each fdm packet with one motor packet, so an exchange is one
// fdm out, one motor packet back.
//
// SITL derives its clock rate from each packet alone (timestamp step over the real gap since the
// previous packet), so packets stamped with simulated time but sent in a catch-up burst make its
// clock leap. This backend stamps them with the real clock times `speed` (SitlStamps, which in
// set-up and at 1x keep SITL's estimate out, at a fresh SITL's 1): SITL then runs at `speed` times
// real time, evenly, and the session paces the physics to the same rate. When the host cannot keep
// up, SITL's clock still runs at `speed` and the flight's x_realtime falls short of it; fly
// warns. Exchanges are strict ping-pong (the next fdm packet only after SITL answered the last)
// because two packets that reach SITL back to back give a near-zero gap and a clock rate spike.
// A stall of the host longer than 150 ms / speed trips SITL's RX loss.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "neatpilot/hil/backends/fc_backend.hpp"
#include "neatpilot/hil/backends/sitl_stamps.hpp"
#include "neatpilot/hil/fc/fc_tune.hpp"
#include "neatpilot/msp/client.hpp"
#include "neatpilot/msp/messages.hpp"

namespace hil {

/// Whether SITL's silence means it is gone: at least 200 fdm packets in a row went unanswered
/// (each waited 10 ms) and the last motor packet is more than 2 s old. On a loaded machine a
/// live SITL has left more than half a second unanswered and flown on; the count keeps a pause
/// of this process, after which one packet may go unanswered, from reading as a dead SITL.
inline bool motorSilenceMeansSitlIsGone(int unanswered_in_a_row,
                                        std::chrono::steady_clock::duration since_last_packet) {
  constexpr int kUnansweredToGiveUp = 200;
  return unanswered_in_a_row >= kUnansweredToGiveUp &&
         since_last_packet > std::chrono::milliseconds(2000);
}

/// Whether Betaflight SITL's gyro and PID loop has never run: MSP_STATUS's cycle time (the PID
/// task's last period) is still 0 after 3 s of set-up. SITL counts its scheduler's cycles in
/// whole microseconds, and when its first pass after start-up comes more than one gyro period
/// late (the machine was busy), its catch-up always lands 1 us or more before the next gyro
/// cycle while it waits only when less than 1 us remains: the gyro task, and with it the RX
/// task's processing and the lifting of BOOT_GRACE_TIME, never runs in that process.
inline bool gyroLoopNeverRan(std::uint16_t status_cycle_time_us,
                             std::chrono::steady_clock::duration since_setup_began) {
  return status_cycle_time_us == 0 && since_setup_began > std::chrono::seconds(3);
}

struct BetaflightSitlOptions {
  std::string host = "127.0.0.1";
  std::uint16_t msp_port = 5761;
  std::uint16_t fdm_port = 9003;
  std::uint16_t rc_port = 9004;
  std::uint16_t motor_port = 9002;  // SITL sends here; we listen
  double period_s = 0.002;  // a whole number of physics steps; SITL wants fdm less than 20 ms apart
  double ready_timeout_s = 30;  // boot grace and calibration before arming is possible
  double speed = 1.0;           // simulated seconds per wall second once start() has returned
  std::optional<FcTune> tune;   // its angle limit set over MSP; empty: Betaflight's (60)
  msp::ClientOptions client{};
  /// Stops the SITL and starts it again, waiting for its ports (set when neatpilot started it):
  /// called when its gyro loop never ran (gyroLoopNeverRan), at most 3 times.
  std::function<void()> restart_sitl;
  /// With restart_sitl: a new SITL process before each episode after the first, so that no
  /// estimator or filter state carries over from the last flight (the loopback's FC, too,
  /// starts each episode from power-on).
  bool restart_each_start = false;
  std::function<void(const std::string&)> notice;  // what set-up did that the user should know
};

/// Which fdm packet a Betaflight SITL reads (sitl.c of its tree). Both take the attitude
/// quaternion (FLU body to ENU world) conjugated by Rx(180 deg), as the Gazebo plugin sends it,
/// and the acceleration as the negated FLU specific force.
enum class SitlFrames {
  /// master from mid-2026 on (Gazebo bridge, sitl_gyro.h): gyro (wx, -wy, wz) of FLU body rates;
  /// it undoes the conjugation and turns ENU into its NWU world
  Gazebo,
  /// the release line up to 2025.12 (MSP_FC_VERSION year below 26): it negates the yaw rate it
  /// reads, so the gyro goes out as (wx, -wy, -wz), it mirrors the quaternion's pitch and yaw
  /// back in its rotation matrix, and its motor packet puts motor 1 last
  Release2025,
};
/// Where Betaflight's motor `motor` (0..3, its own order) sits in the motor packet.
int sitlMotorSlot(SitlFrames frames, int motor);
struct SitlImu {
  std::array<double, 3> gyro;
  std::array<double, 3> acc;
  std::array<double, 4> quat;  // w, x, y, z
};
SitlImu toSitlFrames(const sim::ImuSample& imu, const sim::Quat& attitude_enu,
                     SitlFrames frames = SitlFrames::Gazebo);
/// The frames a SITL of this MSP_FC_VERSION year (years since 2000) reads.
SitlFrames sitlFramesOfVersion(int year_since_2000);

class BetaflightSitlBackend final : public FcBackend {
 public:
  explicit BetaflightSitlBackend(BetaflightSitlOptions options);
  ~BetaflightSitlBackend() override;

  std::string describe() const override;
  bool lockstep() const override { return false; }
  double periodS() const override { return options_.period_s; }
  double speed() const override { return options_.speed; }
  /// Connects MSP, sets ARM and ANGLE on AUX1 (1700..2100 us) as a fresh eeprom lacks them,
  /// sets angle mode's limit (options.angle_limit_deg), and feeds SITL a resting quad until
  /// nothing blocks arming; a SITL whose gyro loop never ran is restarted through
  /// options.restart_sitl, or refused with the reason. Called again for the next episode, it
  /// reconnects.
  void start() override;
  FcOutput exchange(const FcSensors& sensors) override;
  void sendRc(std::span<const std::uint16_t> aetr) override;
  void stop() noexcept override;
  msp::ClientStats linkStats() const override;
  bool mayDriveRealMotors() const override { return false; }
  /// Exchanges that got no motor packet in time and reused the previous outputs.
  std::uint64_t missedReplies() const override { return missed_motor_packets_; }
  /// SITL's arming-disable flags read when it disarmed while flying.
  std::string disarmReason() const override { return disarm_reason_; }
  FcFirmware firmwareIdentity() const override { return firmware_; }

 private:
  /// angle_limit through MSP_PID_ADVANCED: read, changed in place, written back.
  void setAngleLimit(int degrees);
  enum class Readiness { Armable, GyroLoopNeverRan, Unanswered };
  /// Opens the sockets and MSP, checks that the peer is Betaflight SITL.
  void connect();
  /// connect(), the modes and angle limit, then a resting quad until nothing blocks arming.
  /// Throws FcNotReady when arming stays blocked for options_.ready_timeout_s.
  Readiness connectAndWaitUntilArmable();
  void closeLinks();
  void sendFdm(const FcSensors& sensors);
  SitlFrames frames_ = SitlFrames::Gazebo;  // read from the SITL's version as it connects
  /// The firmware's name and PID gains, for flight logs (MSP_BUILD_INFO, MSP_PID).
  void readFirmware(const msp::FcVersion& version, const msp::BoardInfo& board);
  FcFirmware firmware_;
  void reportDisarm();
  bool receiveMotors(FcOutput& out, int timeout_ms);

  BetaflightSitlOptions options_;
  std::unique_ptr<msp::Transport> msp_link_;
  std::unique_ptr<msp::Client> client_;
  int fdm_socket_ = -1;
  int rc_socket_ = -1;
  int motor_socket_ = -1;
  // the fdm and RC timestamps: real seconds since start(), times 1 during start() and times
  // options_.speed after it
  SitlStamps stamps_;
  std::chrono::steady_clock::time_point last_motor_packet_{};
  FcOutput last_output_{};
  std::uint64_t missed_motor_packets_ = 0;
  int unanswered_in_a_row_ = 0;  // fdm packets since the last motor packet
  bool started_ = false;
  int starts_ = 0;  // episodes begun on this backend
  std::string disarm_reason_;
  std::array<std::uint16_t, 16> rc_{};
};

}  // namespace hil
