#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "interrupt.hpp"
#include "neatpilot/hil/fc/virtual_fc.hpp"
#include "neatpilot/host/config/sim_config.hpp"
#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/msp/transport/fd_transport.hpp"
#include "neatpilot/msp/transport/tcp_transport.hpp"

namespace cli {
namespace {

using clock_type = std::chrono::steady_clock;

void makeRaw(int fd) {
  termios tio{};
  if (::tcgetattr(fd, &tio) == 0) {
    ::cfmakeraw(&tio);
    ::tcsetattr(fd, TCSANOW, &tio);
  }
}

struct Pty {
  int master = -1;
  int slave_keepalive = -1;  // held open so the master never reads a hang-up between clients
  std::string path;
};

Pty openPty() {
  Pty p;
  p.master = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (p.master < 0 || ::grantpt(p.master) != 0 || ::unlockpt(p.master) != 0) {
    throw msp::TransportError(msp::TransportErrorKind::Io, "vfc: cannot create a pseudo-terminal");
  }
  p.path = ::ptsname(p.master);
  makeRaw(p.master);
  p.slave_keepalive = ::open(p.path.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (p.slave_keepalive >= 0) makeRaw(p.slave_keepalive);
  return p;
}

int listenTcp(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // the bench's own machine only
  addr.sin_port = htons(port);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(fd, 1) != 0) {
    ::close(fd);
    throw msp::TransportError(
        msp::TransportErrorKind::Busy,
        "vfc: cannot listen on 127.0.0.1:" + std::to_string(port) + " (port in use?)");
  }
  return fd;
}

// Serves one transport until it disconnects or the user interrupts. Real time: one FC loop per
// period on the steady clock; lockstep: the FC runs only on MSP_SIMULATOR frames.
void serve(hil::VirtualFc& fc, msp::Transport& link, int fd, clock_type::time_point boot,
           const std::atomic<bool>& interrupted) {
  const auto period = std::chrono::duration_cast<clock_type::duration>(
      std::chrono::duration<double>(fc.core().runtime().dt_s));
  auto next_loop = clock_type::now();
  std::array<std::uint8_t, 1024> buf{};
  while (!interrupted) {
    const auto now = clock_type::now();
    // sleep until input or the next loop tick, to the nanosecond (a millisecond poll would spin)
    const auto wait =
        fc.lockstep()
            ? std::chrono::nanoseconds(std::chrono::milliseconds(50))
            : std::max(std::chrono::nanoseconds(0),
                       std::chrono::duration_cast<std::chrono::nanoseconds>(next_loop - now));
    const timespec ts{static_cast<time_t>(wait.count() / 1000000000),
                      static_cast<long>(wait.count() % 1000000000)};
    pollfd p{fd, POLLIN, 0};
    const int rc = ::ppoll(&p, 1, &ts, nullptr);
    if (rc > 0) {
      const std::size_t n = link.read(buf, std::chrono::microseconds(0));  // throws on disconnect
      if (!fc.lockstep())
        fc.setClock(std::chrono::duration<double>(clock_type::now() - boot).count());
      fc.receive(std::span<const std::uint8_t>(buf.data(), n), link);
    }
    if (!fc.lockstep() && clock_type::now() >= next_loop) {
      fc.runLoop(std::chrono::duration<double>(clock_type::now() - boot).count());
      next_loop += period;
      if (clock_type::now() - next_loop > 20 * period)
        next_loop = clock_type::now();  // fell behind: resync
    }
  }
}

}  // namespace

int runVfc(int argc, char** argv) {
  CommonOptions common;
  bool pty = false, lockstep = false, no_arm_range = false;
  int tcp_port = 0;
  po::options_description desc("vfc options");
  addCommonOptions(desc, common);
  desc.add_options()("pty", po::bool_switch(&pty),
                     "serve on a new pseudo-terminal and print its path")(
      "tcp", po::value(&tcp_port), "listen on 127.0.0.1:PORT")(
      "lockstep", po::bool_switch(&lockstep),
      "run one FC loop per MSP_SIMULATOR frame instead of on the clock")(
      "no-arm-range", po::bool_switch(&no_arm_range),
      "start without an ARM mode range, like a freshly configured board (fly --provision sets "
      "one)");
  parse(argc, argv, desc);
  if (helpShown(common,
                "usage: neatpilot vfc (--pty | --tcp PORT) [--lockstep] [--no-arm-range]\n\n"
                "Runs neatpilot's virtual FC as an MSP device until Ctrl-C. Fly it with\n"
                "neatpilot fly --fc serial:PATH (or tcp:127.0.0.1:PORT).",
                desc))
    return 0;
  const auto config = setUp(common);
  if (pty == (tcp_port != 0)) throw host::UsageError("give exactly one of --pty and --tcp PORT");
  if (tcp_port < 0 || tcp_port > 65535)
    throw host::UsageError("--tcp " + std::to_string(tcp_port) + ": not a TCP port");
  const auto runtime = hil::compileFcConfig(host::fcConfigFrom(config));
  hil::VirtualFc fc(runtime, lockstep);
  if (no_arm_range) fc.clearArmRange();
  fc.reboot();
  const auto& interrupted = interruptFlag();
  const auto boot = clock_type::now();

  if (pty) {
    const Pty p = openPty();
    msp::FdTransport link(p.master, "pty " + p.path);
    std::cout << p.path << std::endl;  // the one line a script waits for
    spdlog::info("vfc: virtual FC on {} ({}, {} Hz loop)", p.path,
                 lockstep ? "lockstep" : "real time", runtime.config.loop_hz);
    try {
      serve(fc, link, p.master, boot, interrupted);
    } catch (const msp::TransportError& e) {
      spdlog::warn("vfc: {}", e.what());
    }
    if (p.slave_keepalive >= 0) ::close(p.slave_keepalive);
  } else {
    const int listener = listenTcp(static_cast<std::uint16_t>(tcp_port));
    std::cout << "tcp:127.0.0.1:" << tcp_port << std::endl;
    spdlog::info("vfc: virtual FC listening on 127.0.0.1:{}", tcp_port);
    while (!interrupted) {
      pollfd p{listener, POLLIN, 0};
      if (::poll(&p, 1, 100) <= 0) continue;
      const int fd = ::accept4(listener, nullptr, nullptr, SOCK_CLOEXEC);
      if (fd < 0) continue;
      msp::TcpTransport link(fd, "client");
      spdlog::info("vfc: client connected");
      try {
        serve(fc, link, fd, boot, interrupted);
      } catch (const msp::TransportError& e) {
        spdlog::info("vfc: client left ({})", e.what());
      }
    }
    ::close(listener);
  }
  const auto& s = fc.stats();
  spdlog::info("vfc: {} requests, {} MSP_SIMULATOR frames, {} loops, {} error replies", s.requests,
               s.simulator_frames, s.loops, s.error_replies);
  return interrupted ? 130 : 0;  // Ctrl-C is how a device is stopped, and says so
}

}  // namespace cli
