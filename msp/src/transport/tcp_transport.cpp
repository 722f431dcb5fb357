#include "neatpilot/msp/transport/tcp_transport.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>

namespace msp {
namespace {

std::string errnoText(int err) {
  return std::strerror(err);
}

TransportErrorKind kindForConnectErrno(int err) {
  switch (err) {
    case ECONNREFUSED:
      return TransportErrorKind::Refused;
    case EHOSTUNREACH:
    case ENETUNREACH:
      return TransportErrorKind::NotFound;
    case EACCES:
    case EPERM:
      return TransportErrorKind::PermissionDenied;
    default:
      return TransportErrorKind::Io;
  }
}

int pollMs(std::chrono::microseconds timeout) {
  if (timeout.count() <= 0) return 0;
  return static_cast<int>((timeout.count() + 999) / 1000);
}

}  // namespace

TcpTransport::TcpTransport(const std::string& host, std::uint16_t port,
                           std::chrono::milliseconds connect_timeout)
    : peer_(host + ":" + std::to_string(port)),
      host_(host),
      port_(port),
      connect_timeout_(connect_timeout) {
  connect();
}

void TcpTransport::connect() {
  const std::string& host = host_;
  const auto port = port_;
  const auto connect_timeout = connect_timeout_;
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  if (const int rc = getaddrinfo(host.c_str(), service.c_str(), &hints, &found); rc != 0) {
    throw TransportError(TransportErrorKind::NotFound,
                         "tcp:" + peer_ + ": cannot resolve host: " + gai_strerror(rc));
  }
  int last_errno = ECONNREFUSED;
  for (addrinfo* ai = found; ai && fd_ < 0; ai = ai->ai_next) {
    const int fd =
        ::socket(ai->ai_family, ai->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, ai->ai_protocol);
    if (fd < 0) {
      last_errno = errno;
      continue;
    }
    int rc = ::connect(fd, ai->ai_addr, ai->ai_addrlen);
    if (rc != 0 && errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      rc = ::poll(&p, 1, static_cast<int>(connect_timeout.count()));
      if (rc == 0) {
        last_errno = ETIMEDOUT;
        rc = -1;
      } else if (rc > 0) {
        int so_error = 0;
        socklen_t len = sizeof so_error;
        ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &so_error, &len);
        rc = so_error == 0 ? 0 : -1;
        if (so_error) last_errno = so_error;
      } else {
        last_errno = errno;
      }
    } else if (rc != 0) {
      last_errno = errno;
    }
    if (rc == 0) {
      fd_ = fd;
    } else {
      ::close(fd);
    }
  }
  freeaddrinfo(found);
  if (fd_ < 0) {
    const auto kind = kindForConnectErrno(last_errno);
    std::string hint = kind == TransportErrorKind::Refused ? " (is the FC or SITL running?)" : "";
    throw TransportError(kind,
                         "tcp:" + peer_ + ": cannot connect: " + errnoText(last_errno) + hint);
  }
  const int one = 1;
  ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}

TcpTransport::TcpTransport(int connected_fd, std::string peer)
    : fd_(connected_fd), peer_(std::move(peer)) {
  const int flags = ::fcntl(fd_, F_GETFL, 0);
  ::fcntl(fd_, F_SETFL, flags | O_NONBLOCK);
  const int one = 1;
  ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}

TcpTransport::~TcpTransport() {
  if (fd_ >= 0) ::close(fd_);
}

bool TcpTransport::reopen(std::chrono::milliseconds closed_for) {
  if (host_.empty()) return false;
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  std::this_thread::sleep_for(closed_for);
  connect();
  return true;
}

void TcpTransport::write(std::span<const std::uint8_t> bytes) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, 1000) <= 0) {
        throw TransportError(TransportErrorKind::Io, describe() + ": write timed out");
      }
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    throw TransportError(TransportErrorKind::Disconnected,
                         describe() + ": connection lost while writing: " + errnoText(errno));
  }
}

std::size_t TcpTransport::read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) {
  pollfd p{fd_, POLLIN, 0};
  const int rc = ::poll(&p, 1, pollMs(timeout));
  if (rc < 0) {
    if (errno == EINTR) return 0;
    throw TransportError(TransportErrorKind::Io, describe() + ": poll failed: " + errnoText(errno));
  }
  if (rc == 0) return 0;
  const ssize_t n = ::recv(fd_, out.data(), out.size(), 0);
  if (n > 0) return static_cast<std::size_t>(n);
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return 0;
  throw TransportError(TransportErrorKind::Disconnected,
                       describe() + ": connection closed by the peer");
}

}  // namespace msp
