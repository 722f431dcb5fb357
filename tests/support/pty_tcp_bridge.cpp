#include "pty_tcp_bridge.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace nptest {
namespace {

bool writeAll(int fd, const unsigned char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0 && errno == EAGAIN) {
      pollfd out{fd, POLLOUT, 0};
      ::poll(&out, 1, 10);
      continue;
    }
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

}  // namespace

PtyTcpBridge::PtyTcpBridge(int port) : port_(port) {
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) {
    throw std::runtime_error(std::string("pty: ") + std::strerror(errno));
  }
  device_ = ::ptsname(master_);
  termios t{};
  ::tcgetattr(master_, &t);
  ::cfmakeraw(&t);
  ::tcsetattr(master_, TCSANOW, &t);
  if (!connectToPort()) {
    const std::string why = std::strerror(errno);
    ::close(master_);
    throw std::runtime_error("connect to port " + std::to_string(port) + ": " + why);
  }
  thread_ = std::thread([this] { relay(); });
}

bool PtyTcpBridge::connectToPort() {
  if (socket_ >= 0) ::close(socket_);
  socket_ = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port_));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (socket_ < 0 || ::connect(socket_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    const int err = errno;
    if (socket_ >= 0) ::close(socket_);
    socket_ = -1;
    errno = err;
    return false;
  }
  const int one = 1;
  ::setsockopt(socket_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return true;
}

PtyTcpBridge::~PtyTcpBridge() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  if (socket_ >= 0) ::close(socket_);
  ::close(master_);
}

void PtyTcpBridge::relay() {
  std::array<unsigned char, 4096> buf{};
  while (!stop_) {
    if (socket_ < 0) {
      // the firmware's port is gone: what the device sends meanwhile is lost, as on a board
      // that is rebooting
      pollfd in{master_, POLLIN, 0};
      while (::poll(&in, 1, 0) > 0 && (in.revents & POLLIN) &&
             ::read(master_, buf.data(), buf.size()) > 0) {
      }
      if (connectToPort()) {
        ++reconnects_;
      } else {
        ::usleep(50000);
      }
      continue;
    }
    std::array<pollfd, 2> fds{pollfd{master_, POLLIN, 0}, pollfd{socket_, POLLIN, 0}};
    if (::poll(fds.data(), fds.size(), 20) <= 0) continue;
    if (fds[0].revents & POLLIN) {
      const ssize_t n = ::read(master_, buf.data(), buf.size());
      if (n > 0) {
        to_port_ += static_cast<std::uint64_t>(n);
        if (!writeAll(socket_, buf.data(), static_cast<std::size_t>(n))) {
          ::close(socket_);
          socket_ = -1;
          continue;
        }
      } else {
        ::usleep(2000);  // EIO: the last process closed the device
      }
    } else if (fds[0].revents & (POLLHUP | POLLERR)) {
      // no process holds the device open (between two runs): wait for the next one
      ::usleep(2000);
    }
    if (fds[1].revents & (POLLIN | POLLHUP | POLLERR)) {
      const ssize_t n = ::read(socket_, buf.data(), buf.size());
      if (n <= 0) {  // the firmware closed its port
        ::close(socket_);
        socket_ = -1;
        continue;
      }
      if (!writeAll(master_, buf.data(), static_cast<std::size_t>(n))) return;
    }
  }
}

}  // namespace nptest
