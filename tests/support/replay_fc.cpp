#include "replay_fc.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <stdexcept>

#include "neatpilot/msp/framing/decoder.hpp"
#include "neatpilot/msp/framing/encoder.hpp"
#include "neatpilot/msp/transport/fd_transport.hpp"
#include "neatpilot/msp/transport/tcp_transport.hpp"

namespace nptest {

ReplayFc::ReplayFc(const std::vector<CapturedExchange>& capture) {
  for (const auto& e : capture) {
    if (e.rx.empty()) continue;
    msp::Decoder d;
    int frames = 0;
    msp::FrameView request{};
    for (auto b : e.tx) {
      if (d.feed(b) == msp::DecodeEvent::Frame) {
        ++frames;
        request = d.frame();
      }
    }
    if (frames != 1 || d.stats().skipped_bytes != 0) continue;  // multi-frame and noise cases
    const bool v2 = request.version == msp::Version::V2;
    replies_[{v2, request.cmd}] = e.rx;
  }
}

void ReplayFc::serve(msp::Transport& transport, const std::atomic<bool>& stop) {
  msp::Decoder decoder(msp::kFcMaxRequestPayload);
  std::array<std::uint8_t, 512> buf{};
  std::array<std::uint8_t, 64> error_frame{};
  while (!stop) {
    std::size_t n = 0;
    try {
      n = transport.read(buf, std::chrono::milliseconds(20));
    } catch (const msp::TransportError&) {
      return;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const auto event = decoder.feed(buf[i]);
      const auto& st = decoder.stats();
      noise_bytes = st.skipped_bytes + st.checksum_errors + st.oversize + st.malformed;
      if (event != msp::DecodeEvent::Frame) continue;
      const msp::FrameView f = decoder.frame();
      if (f.direction != msp::Direction::Request) continue;
      ++requests_seen;
      if (silent) continue;
      if (ignore_first > 0) {
        --ignore_first;
        continue;
      }
      const bool v2 = f.version == msp::Version::V2;
      try {
        if (auto it = replies_.find({v2, f.cmd}); it != replies_.end()) {
          transport.write(it->second);
        } else {
          const msp::FrameHeader h{f.version, msp::Direction::Error, f.cmd, 0};
          const auto len = msp::encodeFrame(h, {}, error_frame);
          transport.write(std::span<const std::uint8_t>(error_frame.data(), *len));
        }
      } catch (const msp::TransportError&) {
        return;
      }
    }
  }
}

std::unique_ptr<ReplayServer> ReplayServer::tcp() {
  std::unique_ptr<ReplayServer> s(new ReplayServer());
  s->fc_ = std::make_unique<ReplayFc>(loadBetaflightCapture());
  s->listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  if (::bind(s->listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      ::listen(s->listen_fd_, 4) != 0) {
    throw std::runtime_error("replay server: cannot listen on loopback");
  }
  socklen_t len = sizeof addr;
  ::getsockname(s->listen_fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  s->address_ = "tcp:127.0.0.1:" + std::to_string(ntohs(addr.sin_port));
  ReplayServer* self = s.get();
  s->thread_ = std::thread([self] {
    while (!self->stop_) {
      pollfd p{self->listen_fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      const int fd = ::accept4(self->listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
      if (fd < 0) continue;
      msp::TcpTransport conn(fd, "replay-client");
      self->fc_->serve(conn, self->stop_);
    }
  });
  return s;
}

std::unique_ptr<ReplayServer> ReplayServer::pty() {
  std::unique_ptr<ReplayServer> s(new ReplayServer());
  s->fc_ = std::make_unique<ReplayFc>(loadBetaflightCapture());
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0) {
    throw std::runtime_error("replay server: cannot open a pty");
  }
  termios tio{};
  ::tcgetattr(master, &tio);
  ::cfmakeraw(&tio);
  ::tcsetattr(master, TCSANOW, &tio);
  s->pty_master_fd_ = master;
  s->address_ = std::string("serial:") + ::ptsname(master);
  ReplayServer* self = s.get();
  s->thread_ = std::thread([self] {
    msp::FdTransport conn(::dup(self->pty_master_fd_), "pty-master");
    // a pty master reads EIO while no slave is open: keep serving until stopped
    while (!self->stop_) {
      self->fc_->serve(conn, self->stop_);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  return s;
}

ReplayServer::~ReplayServer() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  if (listen_fd_ >= 0) ::close(listen_fd_);
  if (pty_master_fd_ >= 0) ::close(pty_master_fd_);
}

}  // namespace nptest
