#include "neatpilot/hil/backends/inav_hitl_backend.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "neatpilot/hil/backends/inav_setup.hpp"
#include "neatpilot/hil/backends/inav_units.hpp"
#include "neatpilot/hil/fc/virtual_fc.hpp"
#include "neatpilot/msp/fc_flags.hpp"
#include "neatpilot/msp/messages.hpp"

namespace hil {
namespace {

constexpr std::uint16_t kHitlFlags = msp::sim_flag::kEnable | msp::sim_flag::kUseImu |
                                     msp::sim_flag::kExtBatteryVoltage |
                                     msp::sim_flag::kExtendedFlags;

constexpr int kMaxPlausibleMotorValue = 3000;

}  // namespace

InavHitlBackend::InavHitlBackend(msp::Transport& transport, InavHitlOptions options)
    : transport_(transport),
      options_(options),
      client_(transport, options.client),
      acc_lpf_(options.inav_acc_lpf_hz, 1.0 / options.period_s) {}

InavHitlBackend::~InavHitlBackend() {
  stop();
}

std::string InavHitlBackend::describe() const {
  return "INAV HITL on " + transport_.describe();
}

void InavHitlBackend::checkSetup() {
  auto have = readInavSetup(client_, options_.tune.level.has_value());
  // the virtual FC flies the mode its fc.mode setting names, with or without an ANGLE range
  const bool acro = options_.tune.shared.acro;
  if (firmware_ == kVirtualFcVariant) have.angle_range = !acro;
  const auto missing = have.missing(acro);
  if (missing.empty() && (!options_.provision || have.matches(options_.tune))) return;
  std::string list;
  for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
  if (!options_.provision) {
    throw FcNotReady(transport_.describe() + ": the FC lacks " + list +
                     "; set them in the configurator, or run again with --provision");
  }
  const auto changed = provisionInav(client_, have, options_.tune);
  // mode ranges act at once; the receiver, the mixer and the idle only after a reboot
  if (have.receiver_msp && have.multirotor && have.quad_x_mixer && have.matches(options_.tune)) {
    return;
  }
  std::string done;
  for (const auto& c : changed) done += (done.empty() ? "" : ", ") + c;
  client_.request(msp::id::kReboot);
  awaitReboot("set " + done + " and saved");
  const auto after = readInavSetup(client_, options_.tune.level.has_value());
  auto still = after.missing(acro);
  if (!after.matches(options_.tune))
    still.push_back("the airframe's idle and angle limit (or the level loop's tune)");
  if (!still.empty()) {
    std::string lacking;
    for (const auto& m : still) lacking += (lacking.empty() ? "" : ", ") + m;
    throw FcNotReady(transport_.describe() + ": set " + done +
                     " and saved, but after the reboot the FC still lacks " + lacking);
  }
  if (options_.notice) {
    options_.notice(transport_.describe() + ": set " + done +
                    " and saved; the FC rebooted with them");
  }
}

void InavHitlBackend::awaitReboot(const std::string& why) {
  const auto& c = options_.client;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.reboot_timeout_s);
  // a board resets within milliseconds of its reply and a USB port takes a second or two to
  // come back; the first wait lets the old port go before it is opened again
  auto closed_for = std::chrono::milliseconds(1000);
  std::string last;
  while (std::chrono::steady_clock::now() < deadline) {
    if (c.stop) msp::throwIfStopped(c.stop, transport_.describe());
    try {
      if (!transport_.reopen(closed_for)) {
        throw FcNotReady(transport_.describe() + ": " + why +
                         "; the FC reboots: run again once it is back");
      }
      // a client of its own, so that the flight's link counts no time-out of the wait
      auto probing = c;
      probing.timeout = std::chrono::milliseconds(500);
      probing.retries = 1;
      msp::Client probe(transport_, probing);
      (void)probe.get<msp::FcVariant>();
      return;
    } catch (const msp::TransportError& e) {
      last = e.what();
    } catch (const msp::ClientError& e) {
      if (e.kind() == msp::ClientError::Kind::Interrupted) throw;
      last = e.what();
    }
    closed_for = std::chrono::milliseconds(250);
  }
  throw FcNotReady(transport_.describe() + ": " + why + "; the FC rebooted but did not answer " +
                   "within " + std::to_string(std::lround(options_.reboot_timeout_s)) + " s (" +
                   last + "): run again once it is back");
}

void InavHitlBackend::rebootForEpisode() {
  if (options_.reboot_each_start) {
    if (firmware_ != kVirtualFcVariant) {
      throw FcNotReady(transport_.describe() + ": firmware '" + firmware_ +
                       "' runs on its own clock; hitl.lockstep is for neatpilot vfc --lockstep");
    }
    client_.request(msp::id::kReboot);  // the virtual FC powers up again in place
    return;
  }
  if (firmware_ != "INAV" || client_.get<msp::BoardInfo>().board_id != "SITL") {
    throw FcNotReady(transport_.describe() + ": firmware '" + firmware_ +
                     "' is not INAV SITL; only a SITL is rebooted before each episode");
  }
  client_.request(msp::id::kReboot);
  awaitReboot("rebooted INAV SITL for a fresh episode (sitl.fresh_each_episode)");
  firmware_ = client_.get<msp::FcVariant>().code;
}

// HITL enabled before INAV's boot gyro calibration ends keeps it calibrating for ever
void InavHitlBackend::waitForCalibration() {
  constexpr std::uint32_t kCalibrating = 1u << 9;  // SENSORS_CALIBRATING
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration<double>(options_.calibration_timeout_s);
  while (client_.get<msp::InavStatus>().arming_flags & kCalibrating) {
    if (options_.client.stop) msp::throwIfStopped(options_.client.stop, transport_.describe());
    if (std::chrono::steady_clock::now() > deadline) {
      throw FcNotReady(transport_.describe() +
                       ": the FC is still calibrating its sensors; keep it still and level");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

// SITL calibrates its gyro, accelerometer and baro on its own zero readings after boot, and
// HITL enabled before they end stops those updates for good (seen: a fresh boot stays
// SENSORS_CALIBRATING for a whole flight). Once they end, HITL's own baro and gravity
// calibrations finish in about two seconds of HITL data. Some builds never finish without HITL
// data, so a SITL still calibrating after the timeout gets HITL anyway.
void InavHitlBackend::waitForSitlCalibration() {
  constexpr std::uint32_t kCalibrating = 1u << 9;  // SENSORS_CALIBRATING
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(12);
  while ((client_.get<msp::InavStatus>().arming_flags & kCalibrating) &&
         std::chrono::steady_clock::now() < deadline) {
    if (options_.client.stop) msp::throwIfStopped(options_.client.stop, transport_.describe());
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}

void InavHitlBackend::start() {
  stopped_ = false;
  const auto& c = options_.client;
  client_.setWaits(c.timeout, c.retries, c.stop);  // as they were before a stop()
  firmware_ = client_.get<msp::FcVariant>().code;
  if (options_.reboot_each_start || options_.reboot_sitl_each_start) rebootForEpisode();
  const auto version = client_.get<msp::FcVersion>();
  if (firmware_ == "INAV") {
    if (version.major < 6) {
      throw FcNotReady(transport_.describe() + ": INAV " + version.toString() +
                       " has no MSP_SIMULATOR; HITL needs INAV 6 or later");
    }
  } else if (firmware_ == "BTFL") {
    throw FcNotReady(transport_.describe() +
                     ": a Betaflight board takes no synthetic IMU, so it cannot fly in the loop; "
                     "flash INAV for HITL, or use --fc betaflight-sitl or --fc loopback");
  } else if (firmware_ != kVirtualFcVariant) {
    throw FcNotReady(transport_.describe() + ": firmware '" + firmware_ +
                     "' is not INAV; neatpilot's HITL needs INAV 6 or later");
  }
  // INAV's SITL target spins no motors, and its calibrations are waited out its own way
  sitl_ = firmware_ == "INAV" && client_.get<msp::BoardInfo>().board_id == "SITL";
  checkSetup();
  if (firmware_ == "INAV") {
    if (sitl_) {
      waitForSitlCalibration();
    } else {
      waitForCalibration();
    }
  }
  findModeBoxes();
  filter_acc_ = firmware_ == "INAV";  // the virtual FC filters its own, as a board does
  acc_lpf_.reset();
  client_.set(msp::SimulatorRequest::toggle(true));
  hitl_on_ = true;
  arm_gate_open_ = armed_seen_ = false;
  blocking_ = 0;
  settle_polls_ = 0;
  unsettled_altitude_m_ = 0;
  arming_poll_every_ = std::max(1, static_cast<int>(std::lround(0.1 / options_.period_s)));
  since_arming_poll_ = arming_poll_every_ - 1;  // the first exchange reads the flags
}

void InavHitlBackend::findModeBoxes() {
  constexpr std::uint8_t kAngleBox = 1, kFailsafeBox = 27;  // permanent ids, INAV and Betaflight
  const auto boxes = client_.get<msp::BoxIds>();
  angle_bit_ = failsafe_bit_ = -1;
  for (std::size_t i = 0; i < boxes.ids.size(); ++i) {
    if (boxes.ids[i] == kAngleBox) angle_bit_ = static_cast<int>(i);
    if (boxes.ids[i] == kFailsafeBox) failsafe_bit_ = static_cast<int>(i);
  }
  // ten times a second is enough for a telemetry column and costs one request in a hundred
  mode_poll_every_ = std::max(1, static_cast<int>(std::lround(0.1 / options_.period_s)));
  since_mode_poll_ = mode_poll_every_;
  angle_active_ = failsafe_active_ = false;
}

bool InavHitlBackend::pollMode() {
  if (++since_mode_poll_ < mode_poll_every_) return false;
  since_mode_poll_ = 0;
  const auto reply = client_.request(msp::id::kInavStatus);
  if (reply.direction != msp::Direction::Response) return true;
  // MSP2_INAV_STATUS: 13 bytes of fixed fields, then the active-box mask (read in place: the
  // closed loop allocates nothing)
  constexpr std::size_t kBoxMaskOffset = 13;
  auto active = [&](int bit) {
    if (bit < 0) return false;
    const std::size_t byte = kBoxMaskOffset + static_cast<std::size_t>(bit) / 8;
    return byte < reply.payload.size() && ((reply.payload[byte] >> (bit % 8)) & 1) != 0;
  };
  angle_active_ = active(angle_bit_);
  failsafe_active_ = active(failsafe_bit_);
  return true;
}

// Until the FC first arms: its arming flags every 100 ms decide whether AUX1 may go high.
void InavHitlBackend::pollArming() {
  if (++since_arming_poll_ < arming_poll_every_) return;
  since_arming_poll_ = 0;
  const auto reply = client_.request(msp::id::kInavStatus);
  // MSP2_INAV_STATUS: cycle, i2c errors, sensors, load (u16 each), profiles (u8), then the
  // arming flags (u32): read in place, as the closed loop allocates nothing
  constexpr std::size_t kArmingFlagsOffset = 9;
  if (reply.direction != msp::Direction::Response ||
      reply.payload.size() < kArmingFlagsOffset + 4) {
    return;
  }
  std::uint32_t flags = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    flags |= static_cast<std::uint32_t>(reply.payload[kArmingFlagsOffset + i]) << (8 * i);
  }
  blocking_ = msp::inavArmingBlockers(flags);
  // AUX1 stays low while anything blocks: raised now, it would latch the switch; when the switch
  // alone blocks, it latched, and goes low for one poll so that the FC sees it cycle
  arm_gate_open_ = blocking_ == 0;
  if (arm_gate_open_ && firmware_ == "INAV" && settle_polls_ < kSettleLimitPolls) {
    constexpr double kSettledM = 0.25;  // the quad rests where the baro was zeroed
    unsettled_altitude_m_ = client_.get<msp::Altitude>().altitude_cm / 100.0;
    if (std::abs(unsettled_altitude_m_) > kSettledM) {
      arm_gate_open_ = false;
      // an estimate that never settles (no baro) must not keep a board on the ground for good
      if (++settle_polls_ == kSettleLimitPolls) arm_gate_open_ = true;
    } else {
      unsettled_altitude_m_ = 0;
    }
  }
}

std::string InavHitlBackend::armingBlockers() const {
  std::string names;
  for (const auto& n : msp::inavArmingFlagNames(blocking_)) names += (names.empty() ? "" : " ") + n;
  if (blocking_ == 0 && unsettled_altitude_m_ != 0) {
    char text[64];
    std::snprintf(text, sizeof text, "INAV's altitude estimate, %.2f m on the ground",
                  unsettled_altitude_m_);
    names = text;
  }
  return names;
}

FcOutput InavHitlBackend::exchange(const FcSensors& s) {
  msp::SimulatorRequest req;
  req.flags = kHitlFlags;
  // the attitude block stays zero: under USE_IMU INAV estimates attitude from acc and gyro and
  // skips it, so converting the truth every frame would cost three arc functions for nothing
  req.acc_millig = inavAccMilliG(filter_acc_ ? acc_lpf_.apply(s.imu.specific_force_mps2)
                                             : s.imu.specific_force_mps2);
  req.gyro_dps_x16 = inavGyroDpsX16(s.imu.gyro_radps);
  req.baro_pa = pressure_.pressurePa(s.altitude_m);
  req.mag = inavMagBody(s.attitude);  // all zero would read as a failure
  if (options_.send_gps) inavGpsFields(s.position_m, s.velocity_mps, req);
  // rounded half up by truncation (no libm call per frame); NaN and negatives read 0
  const double decivolt = s.battery_v * 10;
  req.vbat_decivolt = decivolt > 0 ? static_cast<std::uint8_t>(std::min(decivolt + 0.5, 255.0)) : 0;
  std::array<std::uint8_t, 64> payload{};
  msp::Writer w(payload);
  req.encode(w);
  const auto reply = client_.request(msp::id::kInavSimulator, w.written());
  FcOutput out;
  if (reply.direction == msp::Direction::Response) {
    if (const auto r = msp::SimulatorReply::decode(reply.payload)) {
      out.armed = r->armed();
      out.has_attitude_estimate = true;
      out.estimate_roll_deg = r->attitude_decideg[0] / 10.0;
      out.estimate_pitch_deg = r->attitude_decideg[1] / 10.0;
    }
  }
  const auto motors = client_.get<msp::Motor>();
  const double span = options_.motor_max_us - options_.motor_min_us;
  for (std::size_t i = 0; i < out.motors.size() && i < motors.count; ++i) {
    // no motor protocol reports beyond 3000 (PWM 1000..2000, DShot 48..2047): such a value is
    // a broken FC or link, and flown as full throttle it would look like a flight
    if (motors.value[i] > kMaxPlausibleMotorValue) {
      throw msp::ClientError(msp::ClientError::Kind::BadPayload,
                             transport_.describe() + ": MSP_MOTOR reports motor " +
                                 std::to_string(i + 1) + " at " + std::to_string(motors.value[i]) +
                                 ", beyond any motor protocol's range; the FC's data cannot be "
                                 "trusted");
    }
    out.motors[i] = std::clamp((motors.value[i] - options_.motor_min_us) / span, 0.0, 1.0);
  }
  if (!out.armed) out.motors.fill(0.0);
  if (out.armed) {
    armed_seen_ = arm_gate_open_ = true;
  } else if (!armed_seen_) {
    pollArming();
  }
  if (pollMode() && out.armed) {
    // INAV's altitude estimate (baro, no GPS): read with the mode, ten times a second
    out.has_altitude_estimate = true;
    out.estimate_altitude_m = client_.get<msp::Altitude>().altitude_cm / 100.0;
  }
  out.mode = !out.armed         ? FcMode::Disarmed
             : failsafe_active_ ? FcMode::Failsafe
             : angle_active_    ? FcMode::Angle
                                : FcMode::Acro;
  return out;
}

void InavHitlBackend::sendRc(std::span<const std::uint16_t> aetr) {
  msp::SetRawRc rc;
  rc.count = static_cast<std::uint8_t>(std::min(aetr.size(), msp::SetRawRc::kMaxChannels));
  std::copy_n(aetr.begin(), rc.count, rc.channel_us.begin());
  client_.set(rc);
}

bool InavHitlBackend::mayDriveRealMotors() const {
  return firmware_ != kVirtualFcVariant && !sitl_;  // SITL has no motors to spin
}

void InavHitlBackend::stop() noexcept {
  if (stopped_) return;
  stopped_ = true;
  // disarm with the switch first, then leave HITL (which disarms too); each may fail if the
  // link is gone, and neither failure may hide the other. After Ctrl-C too, yet within half a
  // second whatever the peer does: an FC answers these in milliseconds, and a peer that never
  // answered anything gets the frames without a wait
  client_.setWaits(std::min(options_.client.timeout, std::chrono::milliseconds(100)),
                   std::min(options_.client.retries, 1), nullptr);
  const bool answers = client_.stats().replies > 0;
  try {
    msp::SetRawRc safe;
    safe.count = 8;
    std::copy(kSafeRcFrameUs.begin(), kSafeRcFrameUs.end(), safe.channel_us.begin());
    answers ? client_.set(safe) : client_.post(safe);
  } catch (...) {
  }
  if (hitl_on_) {
    try {
      const auto off = msp::SimulatorRequest::toggle(false);
      answers ? client_.set(off) : client_.post(off);
      hitl_on_ = false;
    } catch (...) {
    }
  }
}

}  // namespace hil
