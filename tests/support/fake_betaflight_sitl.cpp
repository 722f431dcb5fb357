// A stand-in for a Betaflight SITL whose gyro loop never ran: it answers set-up over MSP on TCP
// 5761 as Betaflight does, but its MSP_STATUS reports a cycle time of 0 and BOOT_GRACE_TIME for
// good, and it answers every fdm packet (UDP 9003) with a motor packet of idle motors (to UDP
// 9002). Each launch prints one "fake SITL started" line, so a test counts in the SITL's log how
// often neatpilot started it. With FAKE_SITL_DEAF_FIRST_LAUNCH set, its first launch in a
// directory listens on 5761 but never accepts, as a stuck SITL did once. Ends on SIGTERM (the
// default action).
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <span>
#include <vector>

#include "neatpilot/msp/framing/decoder.hpp"
#include "neatpilot/msp/framing/encoder.hpp"
#include "neatpilot/msp/ids.hpp"
#include "neatpilot/msp/messages.hpp"

namespace {

constexpr std::uint16_t kMspPort = 5761, kFdmPort = 9003, kRcPort = 9004, kMotorPort = 9002;
constexpr std::uint8_t kArmingFlagCount = 26;  // Betaflight's count; the last is ARM_SWITCH
constexpr std::uint32_t kBootGraceTime = 1u << 9;

sockaddr_in loopback(std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  return a;
}

int boundSocket(int type, std::uint16_t port) {
  const int fd = ::socket(AF_INET, type | SOCK_CLOEXEC, 0);
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  const auto a = loopback(port);
  if (fd < 0 || ::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    std::perror("fake SITL: bind");
    std::_Exit(1);
  }
  return fd;
}

// The reply's payload for one request, or nullopt for a command it does not serve.
std::optional<std::vector<std::uint8_t>> answer(const msp::FrameView& request) {
  std::array<std::uint8_t, 256> buffer{};
  msp::Writer w(buffer);
  switch (request.cmd) {
    case msp::id::kFcVariant:
      msp::FcVariant{"BTFL"}.encode(w);
      break;
    case msp::id::kFcVersion:
      msp::FcVersion{26, 12, 0, "2026.12.0"}.encode(w);  // master's
      break;
    case msp::id::kBoardInfo: {
      msp::BoardInfo b;
      b.board_id = "SITL";
      b.target_name = "SITL";
      b.encode(w);
      break;
    }
    case msp::id::kPidAdvanced:
      for (int i = 0; i < 20; ++i) w.u8(0);
      break;
    case msp::id::kBuildInfo:
      msp::BuildInfo{"Dec 25 2026", "12:00:00", "fa4e51e"}.encode(w);
      break;
    case msp::id::kPid:  // roll, pitch, yaw, level, mag: master's defaults
      for (int v : {45, 80, 30, 47, 84, 34, 45, 80, 0, 50, 75, 75, 40, 0, 0}) {
        w.u8(static_cast<std::uint8_t>(v));
      }
      break;
    case msp::id::kSetModeRange:
    case msp::id::kSetPidAdvanced:
      break;
    case msp::id::kStatus: {
      msp::Status s;
      s.cycle_time_us = 0;  // the PID task has never run
      s.sensors = 1 | (1 << 5);
      s.has_arming_flags = true;
      s.arming_disable_flag_count = kArmingFlagCount;
      s.arming_disable_flags = kBootGraceTime | (1u << (kArmingFlagCount - 1));
      s.encode(w);
      break;
    }
    default:
      return std::nullopt;
  }
  const auto written = w.written();
  return std::vector<std::uint8_t>(written.begin(), written.end());
}

// Answers what the client sent; false once it closed the connection.
bool serveMsp(int client, msp::Decoder& decoder) {
  std::array<std::uint8_t, 512> in{};
  const auto n = ::read(client, in.data(), in.size());
  if (n <= 0) return false;
  std::span<const std::uint8_t> rest(in.data(), static_cast<std::size_t>(n));
  while (!rest.empty()) {
    msp::DecodeEvent event{};
    const auto used = decoder.feed(rest, event);
    rest = rest.subspan(used);
    if (event != msp::DecodeEvent::Frame) continue;
    const auto& request = decoder.frame();
    const auto payload = answer(request);
    const msp::FrameHeader header{request.version,
                                  payload ? msp::Direction::Response : msp::Direction::Error,
                                  request.cmd, 0};
    const std::vector<std::uint8_t> empty;
    std::array<std::uint8_t, 600> out{};
    const auto size = msp::encodeFrameBytes(header, payload ? *payload : empty, out);
    if (size > 0 && ::write(client, out.data(), size) < 0) return false;
  }
  return true;
}

}  // namespace

int main() {
  const int listener = boundSocket(SOCK_STREAM, kMspPort);
  ::listen(listener, 4);
  const int fdm = boundSocket(SOCK_DGRAM, kFdmPort);
  const int rc = boundSocket(SOCK_DGRAM, kRcPort);
  std::printf("fake SITL started\n");
  std::fflush(stdout);
  const char* deaf = std::getenv("FAKE_SITL_DEAF_FIRST_LAUNCH");
  if (deaf && *deaf && !std::filesystem::exists("launched")) {
    std::ofstream("launched").close();
    for (;;) ::pause();  // connections queue up, none is taken
  }
  std::ofstream("launched").close();
  int client = -1;
  msp::Decoder decoder;
  for (;;) {
    std::array<pollfd, 4> fds{pollfd{listener, POLLIN, 0}, pollfd{fdm, POLLIN, 0},
                              pollfd{rc, POLLIN, 0}, pollfd{client, POLLIN, 0}};
    if (::poll(fds.data(), client >= 0 ? 4 : 3, 1000) < 0) continue;
    if (fds[0].revents & POLLIN) {
      if (client >= 0) ::close(client);  // one MSP client at a time, the newest, as SITL
      client = ::accept4(listener, nullptr, nullptr, SOCK_CLOEXEC);
      decoder.reset();
    }
    std::array<std::uint8_t, 256> packet{};
    if (fds[1].revents & POLLIN && ::recv(fdm, packet.data(), packet.size(), 0) > 0) {
      const std::array<float, 4> idle{};
      const auto to = loopback(kMotorPort);
      ::sendto(fdm, idle.data(), sizeof idle, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    }
    if (fds[2].revents & POLLIN) ::recv(rc, packet.data(), packet.size(), 0);
    if (client >= 0 && fds[3].revents & (POLLIN | POLLHUP | POLLERR) &&
        !serveMsp(client, decoder)) {
      ::close(client);
      client = -1;
    }
  }
}
