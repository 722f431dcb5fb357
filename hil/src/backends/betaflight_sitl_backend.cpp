#include "neatpilot/hil/backends/betaflight_sitl_backend.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>
#include <vector>

#include "neatpilot/msp/fc_flags.hpp"
#include "neatpilot/msp/messages.hpp"
#include "neatpilot/msp/transport/tcp_transport.hpp"
#include "neatpilot/sim/units.hpp"

namespace hil {
namespace {

constexpr int kMaxSitlRestarts = 3;

// what a 2025.12 SITL built as released does on a VM: late MSP replies, endless calibration
constexpr const char* kStarvedSchedulerHint =
    " (if this is a Betaflight 2025.12 SITL built as released: it starves its own scheduler on a "
    "host that "
    "preempts it, such as a VM: build it with `neatpilot firmware build --target SITL`, which "
    "adds master's two SITL scheduling fixes)";

// packed as SITL reads them: native endian, no padding between doubles
struct FdmPacket {
  double timestamp;
  double gyro_rpy[3];
  double acc_xyz[3];
  double quat_wxyz[4];
  double velocity_xyz[3];
  double position_xyz[3];
  double pressure;
};
static_assert(sizeof(FdmPacket) == 144);

struct RcPacket {
  double timestamp;
  std::uint16_t channels[16];
};
static_assert(sizeof(RcPacket) == 40);

struct MotorPacket {
  float motor_speed[4];
};

// The address of this machine that packets to `host` leave from: SITL sends its motors back
// to it, and two SITLs on two hosts (network namespaces, containers) each reach their own socket.
in_addr localAddressFacing(const std::string& host, std::uint16_t port) {
  in_addr local{};
  local.s_addr = htonl(INADDR_LOOPBACK);
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return local;
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(port);
  sockaddr_in from{};
  socklen_t len = sizeof from;
  // connect() on UDP sends nothing: it only picks the route and with it the source address
  if (::inet_pton(AF_INET, host.c_str(), &to.sin_addr) == 1 &&
      ::connect(fd, reinterpret_cast<sockaddr*>(&to), sizeof to) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&from), &len) == 0) {
    local = from.sin_addr;
  }
  ::close(fd);
  return local;
}

int udpSocket(std::uint16_t bind_port, in_addr bind_address = {htonl(INADDR_LOOPBACK)}) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0)
    throw msp::TransportError(msp::TransportErrorKind::Io,
                              "betaflight-sitl: cannot create a UDP socket");
  if (bind_port) {
    const int one = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr = bind_address;
    a.sin_port = htons(bind_port);
    if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      ::close(fd);
      throw msp::TransportError(msp::TransportErrorKind::Busy,
                                "betaflight-sitl: UDP port " + std::to_string(bind_port) +
                                    " is taken (another simulator attached to SITL?)");
    }
  }
  return fd;
}

void sendTo(int fd, const std::string& host, std::uint16_t port, const void* data, std::size_t n) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  ::inet_pton(AF_INET, host.c_str(), &a.sin_addr);
  ::sendto(fd, data, n, 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
}

}  // namespace

SitlImu toSitlFrames(const sim::ImuSample& imu, const sim::Quat& q_enu, SitlFrames frames) {
  SitlImu out;
  const auto& w = imu.gyro_radps;
  const auto& f = imu.specific_force_mps2;
  out.acc = {-f.x(), -f.y(), -f.z()};
  out.gyro = {w.x(), -w.y(), frames == SitlFrames::Gazebo ? w.z() : -w.z()};
  // the Gazebo plugin's form: the FLU-body to ENU-world quaternion conjugated by Rx(180 deg);
  // master undoes that and turns ENU into its NWU world, 2025.12 mirrors pitch and yaw back in
  // its rotation matrix
  out.quat = {q_enu.w(), q_enu.x(), -q_enu.y(), -q_enu.z()};
  return out;
}

int sitlMotorSlot(SitlFrames frames, int motor) {
  // 2025.12 writes motor 1 last, in the order of Gazebo's older plugin
  constexpr std::array<int, 4> kRelease2025{3, 0, 1, 2};
  return frames == SitlFrames::Gazebo ? motor : kRelease2025[static_cast<std::size_t>(motor)];
}

SitlFrames sitlFramesOfVersion(int year_since_2000) {
  return year_since_2000 < 26 ? SitlFrames::Release2025 : SitlFrames::Gazebo;
}

BetaflightSitlBackend::BetaflightSitlBackend(BetaflightSitlOptions options)
    : options_(std::move(options)) {
  rc_.fill(1000);
  rc_[0] = rc_[1] = rc_[3] = 1500;
}

BetaflightSitlBackend::~BetaflightSitlBackend() {
  stop();
  closeLinks();
}

void BetaflightSitlBackend::closeLinks() {
  for (int* fd : {&fdm_socket_, &rc_socket_, &motor_socket_}) {
    if (*fd >= 0) ::close(*fd);
    *fd = -1;
  }
  // SITL serves one MSP client per port: the old connection goes before a new one opens
  client_.reset();
  msp_link_.reset();
}

std::string BetaflightSitlBackend::describe() const {
  return "Betaflight SITL at " + options_.host;
}

msp::ClientStats BetaflightSitlBackend::linkStats() const {
  return client_ ? client_->stats() : msp::ClientStats{};
}

void BetaflightSitlBackend::sendFdm(const FcSensors& s) {
  const SitlImu imu = toSitlFrames(s.imu, s.attitude, frames_);
  FdmPacket p{};
  p.timestamp = stamps_.next(std::chrono::steady_clock::now());
  std::memcpy(p.gyro_rpy, imu.gyro.data(), sizeof p.gyro_rpy);
  std::memcpy(p.acc_xyz, imu.acc.data(), sizeof p.acc_xyz);
  std::memcpy(p.quat_wxyz, imu.quat.data(), sizeof p.quat_wxyz);
  // the virtual GPS reads lon, lat, alt: a fixed spot, the altitude from the physics
  p.position_xyz[0] = 8.5417;
  p.position_xyz[1] = 47.3769;
  p.position_xyz[2] = s.altitude_m;
  p.pressure = sim::isa::pressurePa(s.altitude_m);
  sendTo(fdm_socket_, options_.host, options_.fdm_port, &p, sizeof p);
}

bool BetaflightSitlBackend::receiveMotors(FcOutput& out, int timeout_ms) {
  pollfd pfd{motor_socket_, POLLIN, 0};
  if (::poll(&pfd, 1, timeout_ms) <= 0) return false;
  MotorPacket m{};
  const ssize_t n = ::recv(motor_socket_, &m, sizeof m, 0);
  if (n != static_cast<ssize_t>(sizeof m)) return false;
  for (int i = 0; i < 4; ++i) {
    // SITL sends 0..1; anything else (NaN passes a clamp) is a broken peer, not a command
    const double v = m.motor_speed[sitlMotorSlot(frames_, i)];
    if (!std::isfinite(v) || v < -0.01 || v > 1.01) {
      throw msp::ClientError(msp::ClientError::Kind::BadPayload,
                             "Betaflight SITL's motor packet gives motor " + std::to_string(i + 1) +
                                 " " + std::to_string(v) +
                                 ", outside 0..1; the SITL's data cannot be trusted");
    }
    out.motors[static_cast<std::size_t>(i)] = std::clamp(v, 0.0, 1.0);
  }
  // drain stale packets so the next exchange reads the answer to its own fdm
  while (::recv(motor_socket_, &m, sizeof m, MSG_DONTWAIT) == static_cast<ssize_t>(sizeof m)) {
  }
  return true;
}

void BetaflightSitlBackend::start() {
  if (starts_++ > 0 && options_.restart_each_start && options_.restart_sitl) {
    closeLinks();
    options_.restart_sitl();
  }
  for (int restarts = 0;; ++restarts) {
    const bool may_restart = options_.restart_sitl && restarts < kMaxSitlRestarts;
    Readiness readiness{};
    try {
      readiness = connectAndWaitUntilArmable();
    } catch (const msp::ClientError& e) {
      if (e.kind() != msp::ClientError::Kind::Timeout) throw;
      if (!may_restart)
        throw msp::ClientError(e.kind(), e.what() + std::string(kStarvedSchedulerHint));
      readiness = Readiness::Unanswered;
    } catch (const msp::TransportError& e) {
      // a SITL neatpilot started that stopped taking connections (seen once on master: its
      // listen queue full, nothing accepted): a new process helps
      if (!may_restart) throw;
      readiness = Readiness::Unanswered;
    }
    if (readiness == Readiness::Armable) break;
    // the gyro loop never ran, or MSP went unanswered: only a new SITL process helps
    if (!may_restart && readiness == Readiness::GyroLoopNeverRan) {
      closeLinks();
      throw FcNotReady(
          "Betaflight SITL's gyro and PID loop has not run since it started" +
          std::string(restarts > 0 ? " (nor after " + std::to_string(restarts) + " restarts)"
                                   : "") +
          ": its scheduler missed its first gyro cycle while the machine was busy and never "
          "catches up, so nothing lifts BOOT_GRACE_TIME; " +
          (options_.restart_sitl
               ? std::string("try again when the machine is less busy")
               : std::string("restart that SITL, or let neatpilot start it (and start it "
                             "again in this case) with --sitl-binary PATH")));
    }
    if (options_.notice) {
      options_.notice(readiness == Readiness::GyroLoopNeverRan
                          ? "Betaflight SITL's gyro loop did not start (the machine was busy as "
                            "it booted); starting it again"
                          : "Betaflight SITL did not answer MSP in time; starting it again");
    }
    closeLinks();
    options_.restart_sitl();
  }
  started_ = true;
  // the flight's silence without a motor packet counts from here, not from before set-up
  last_motor_packet_ = std::chrono::steady_clock::now();
  unanswered_in_a_row_ = 0;
  stamps_.setSpeed(last_motor_packet_, options_.speed);
}

void BetaflightSitlBackend::connect() {
  closeLinks();  // a backend flies episode after episode (evaluate); each starts afresh
  fdm_socket_ = udpSocket(0);
  rc_socket_ = udpSocket(0);
  motor_socket_ =
      udpSocket(options_.motor_port, localAddressFacing(options_.host, options_.fdm_port));
  const auto now = std::chrono::steady_clock::now();
  stamps_.start(now, 1.0);
  // set-up leaves SITL's clock rate as it is (every stamp steps past its estimate): a fresh SITL
  // keeps 1, so its clock, and with it the boot grace time, runs at real time however late its
  // threads read our packets on a loaded machine (beside two busy loops: 17 of 17 fresh SITLs
  // armed this way, 3 of 5 when set-up let SITL learn its rate from our gaps)
  stamps_.setSpeed(now, 1.0);
  last_motor_packet_ = now;
  missed_motor_packets_ = 0;
  unanswered_in_a_row_ = 0;
  // SITL serves one MSP client per port and may handle the last connection's close after it
  // accepted the next (its log: new connection, close, new connection), dropping the new one:
  // try again a moment later. A SITL just started on a busy machine accepts before its MSP
  // task answers, at times for more than 5 s (a fresh SITL per episode beside a compile): its
  // first replies get 20 s; five failed connections end the wait sooner.
  const auto answer_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  msp::FcVariant variant;
  msp::BoardInfo board;
  msp::FcVersion version;
  for (int failed_connects = 0;;) {
    if (options_.client.stop) msp::throwIfStopped(options_.client.stop, "Betaflight SITL");
    try {
      msp_link_ = std::make_unique<msp::TcpTransport>(options_.host, options_.msp_port);
      client_ = std::make_unique<msp::Client>(*msp_link_, options_.client);
      variant = client_->get<msp::FcVariant>();
      board = client_->get<msp::BoardInfo>();
      version = client_->get<msp::FcVersion>();
      break;
    } catch (const msp::TransportError& e) {
      client_.reset();
      msp_link_.reset();
      if (++failed_connects == 5 || std::chrono::steady_clock::now() >= answer_deadline) {
        throw msp::TransportError(
            e.kind(), std::string(e.what()) +
                          "; is Betaflight SITL running? neatpilot starts one itself with "
                          "--sitl-binary PATH (or NEATPILOT_BETAFLIGHT_SITL=PATH)");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    } catch (const msp::ClientError& e) {
      if (e.kind() != msp::ClientError::Kind::Timeout ||
          std::chrono::steady_clock::now() >= answer_deadline) {
        throw;
      }
      client_.reset();
      msp_link_.reset();
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  }
  if (variant.code != "BTFL" || board.target_name != "SITL") {
    throw FcNotReady(msp_link_->describe() + ": expected Betaflight SITL, found " + variant.code +
                     " " + board.target_name);
  }
  frames_ = sitlFramesOfVersion(version.major);
  readFirmware(version, board);
}

void BetaflightSitlBackend::readFirmware(const msp::FcVersion& version,
                                         const msp::BoardInfo& board) {
  firmware_.revision = "Betaflight " + version.toString() + " " + board.target_name;
  firmware_.board =
      board.board_name.empty() ? board.target_name : board.manufacturer_id + " " + board.board_name;
  firmware_.settings.clear();
  msp::Reply reply;
  try {
    const auto build = client_->get<msp::BuildInfo>();
    firmware_.revision =
        "Betaflight " + version.toString() + " (" + build.git_revision + ") " + board.target_name;
    // MSP_PID: P, I, D as bytes for roll, pitch, yaw, level, ... (the header's order)
    reply = client_->request(msp::id::kPid);
  } catch (const msp::ClientError&) {
    return;  // a log without them: not a reason to refuse the flight
  }
  if (reply.direction != msp::Direction::Response) return;
  constexpr const char* kNames[] = {"rollPID", "pitchPID", "yawPID", "levelPID"};
  for (std::size_t k = 0; k < 4 && reply.payload.size() >= 3 * (k + 1); ++k) {
    const auto* g = &reply.payload[3 * k];
    firmware_.settings.emplace_back(
        kNames[k], std::to_string(g[0]) + "," + std::to_string(g[1]) + "," + std::to_string(g[2]));
  }
}

BetaflightSitlBackend::Readiness BetaflightSitlBackend::connectAndWaitUntilArmable() {
  connect();
  // a fresh eeprom has no modes: ARM and ANGLE both on AUX1 1700..2100 us, or for a pilot of
  // acro no ANGLE (slot 1 written as a range of no width, which is off)
  const bool acro = options_.tune && options_.tune->acro;
  for (const std::uint8_t slot :
       {std::uint8_t{0}, std::uint8_t{1}}) {  // slot 0 ARM (id 0), slot 1 ANGLE (id 1)
    const bool off = acro && slot == 1;
    msp::SetModeRange m;
    m.slot = slot;
    m.range = {slot, 0, off ? std::uint8_t{0} : msp::modeRangeStepFromUs(kArmRangeMinUs),
               off ? std::uint8_t{0} : msp::modeRangeStepFromUs(kArmRangeMaxUs)};
    m.has_link = true;
    client_->set(m);
  }
  if (options_.tune) {
    setAngleLimit(static_cast<int>(std::lround(options_.tune->angle_limit_deg)));
  }
  // feed a quad at rest with AUX1 low until nothing blocks arming (boot grace, calibration)
  const auto begun = std::chrono::steady_clock::now();
  const auto deadline = begun + std::chrono::duration<double>(options_.ready_timeout_s);
  FcSensors rest;
  rest.imu.specific_force_mps2 = {0, 0, sim::kStandardGravity};
  std::uint32_t flags = ~0u;
  std::uint8_t flag_count = 0;
  int tick = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    if (options_.client.stop) msp::throwIfStopped(options_.client.stop, msp_link_->describe());
    sendFdm(rest);
    sendRc(std::span<const std::uint16_t>(rc_.data(), 8));
    FcOutput ignored;
    receiveMotors(ignored, 5);
    std::this_thread::sleep_for(std::chrono::milliseconds(15));
    if (++tick % 10 == 0) {
      const auto s = client_->get<msp::Status>();
      flag_count = s.arming_disable_flag_count;
      flags =
          s.arming_disable_flags & ~(1u << (s.arming_disable_flag_count - 1));  // ARM_SWITCH aside
      if (flags == 0 && tick > 65) return Readiness::Armable;
      if (gyroLoopNeverRan(s.cycle_time_us, std::chrono::steady_clock::now() - begun)) {
        return Readiness::GyroLoopNeverRan;
      }
    }
  }
  std::string names;
  for (const auto& n : msp::betaflightArmingDisableNames(flags, flag_count))
    names += (names.empty() ? "" : " ") + n;
  char hex[16];
  std::snprintf(hex, sizeof hex, "0x%x", flags);
  const bool starved =
      frames_ == SitlFrames::Release2025 && names.find("CALIBRATING") != std::string::npos;
  throw FcNotReady("Betaflight SITL still blocks arming after " +
                   std::to_string(std::lround(options_.ready_timeout_s)) + " s: " + names + " (" +
                   hex + "); see fc-info --fc betaflight-sitl" +
                   (starved ? kStarvedSchedulerHint : ""));
}

void BetaflightSitlBackend::setAngleLimit(int degrees) {
  // MSP_PID_ADVANCED and its SET are laid out alike; angle_limit is byte 17 (msp.c)
  constexpr std::size_t kAngleLimitOffset = 17;
  const auto reply = client_->request(msp::id::kPidAdvanced);
  if (reply.direction != msp::Direction::Response || reply.payload.size() <= kAngleLimitOffset) {
    throw FcNotReady(msp_link_->describe() + ": MSP_PID_ADVANCED gave no angle_limit (" +
                     std::to_string(reply.payload.size()) + " bytes)");
  }
  std::vector<std::uint8_t> payload(reply.payload.begin(), reply.payload.end());
  payload[kAngleLimitOffset] = static_cast<std::uint8_t>(std::clamp(degrees, 10, 80));
  if (client_->request(msp::id::kSetPidAdvanced, payload).direction != msp::Direction::Response) {
    throw FcNotReady(msp_link_->describe() + ": Betaflight refused MSP_SET_PID_ADVANCED");
  }
}

FcOutput BetaflightSitlBackend::exchange(const FcSensors& s) {
  sendFdm(s);
  FcOutput out;
  // strict ping-pong: the next fdm packet goes out only after SITL answered this one, as two
  // packets that reach SITL back to back make it estimate a huge clock rate (see the header)
  if (receiveMotors(out, 10)) {
    const double mean = (out.motors[0] + out.motors[1] + out.motors[2] + out.motors[3]) / 4;
    out.armed = mean > 0.01;  // armed SITL idles its motors; disarmed it sends zeros
    // start() put ANGLE on the AUX1 range that arms, so an armed SITL is in angle mode
    out.mode = !out.armed                             ? FcMode::Disarmed
               : options_.tune && options_.tune->acro ? FcMode::Acro
                                                      : FcMode::Angle;
    if (last_output_.armed && !out.armed) reportDisarm();
    last_output_ = out;
    last_motor_packet_ = std::chrono::steady_clock::now();
    unanswered_in_a_row_ = 0;
    return out;
  }
  // SITL sends one motor packet per PID loop that follows an fdm packet, so two fdm packets in
  // one loop get one answer: hold the last outputs. Under load SITL can leave a second or so
  // unanswered and fly on; give up only after 2 s and 200 unanswered exchanges (each waited
  // 10 ms, so a pause of this process alone does not count)
  ++missed_motor_packets_;
  ++unanswered_in_a_row_;
  stamps_.replyMissed();
  if (motorSilenceMeansSitlIsGone(unanswered_in_a_row_,
                                  std::chrono::steady_clock::now() - last_motor_packet_)) {
    throw msp::TransportError(msp::TransportErrorKind::Disconnected,
                              "betaflight-sitl: no motor packet for 2 s (SITL stopped?)");
  }
  return last_output_;
}

void BetaflightSitlBackend::reportDisarm() {
  // the flight goes on (the quad falls); fly reports why SITL let go
  try {
    const auto st = client_->get<msp::Status>();
    std::string why;
    for (const auto& n :
         msp::betaflightArmingDisableNames(st.arming_disable_flags, st.arming_disable_flag_count))
      why += (why.empty() ? "" : " ") + n;
    disarm_reason_ = why.empty() ? "no arming-disable flag set" : why;
  } catch (const std::exception& e) {
    disarm_reason_ = std::string("status unavailable: ") + e.what();
  }
}

void BetaflightSitlBackend::sendRc(std::span<const std::uint16_t> aetr) {
  for (std::size_t i = 0; i < rc_.size(); ++i) rc_[i] = i < aetr.size() ? aetr[i] : 1000;
  RcPacket p{};
  p.timestamp = stamps_.current(std::chrono::steady_clock::now());
  std::memcpy(p.channels, rc_.data(), sizeof p.channels);
  sendTo(rc_socket_, options_.host, options_.rc_port, &p, sizeof p);
}

void BetaflightSitlBackend::stop() noexcept {
  if (!started_) return;
  started_ = false;
  try {
    for (int i = 0; i < 5; ++i) sendRc(kSafeRcFrameUs);  // UDP may drop one
  } catch (...) {
  }
}

}  // namespace hil
