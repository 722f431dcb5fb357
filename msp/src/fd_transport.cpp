#include "neatpilot/msp/fd_transport.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace msp {

FdTransport::FdTransport(int fd, std::string name) : fd_(fd), name_(std::move(name)) {}

FdTransport::~FdTransport() {
  if (fd_ >= 0) ::close(fd_);
}

void FdTransport::write(std::span<const std::uint8_t> bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) {
      pollfd p{fd_, POLLOUT, 0};
      if (::poll(&p, 1, 1000) <= 0)
        throw TransportError(TransportErrorKind::Io, name_ + ": write timed out");
      continue;
    }
    throw TransportError(TransportErrorKind::Disconnected,
                         name_ + ": write failed: " + std::strerror(errno));
  }
}

std::size_t FdTransport::read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) {
  pollfd p{fd_, POLLIN, 0};
  const int ms = timeout.count() <= 0 ? 0 : static_cast<int>((timeout.count() + 999) / 1000);
  const int rc = ::poll(&p, 1, ms);
  if (rc < 0 && errno == EINTR) return 0;
  if (rc <= 0) return 0;
  const ssize_t n = ::read(fd_, out.data(), out.size());
  if (n > 0) return static_cast<std::size_t>(n);
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
  throw TransportError(TransportErrorKind::Disconnected, name_ + ": peer closed");
}

}  // namespace msp
