#include "fd_io.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "neatpilot/msp/transport/transport.hpp"

namespace msp::detail {

void writeAll(int fd, std::span<const std::uint8_t> bytes, const std::string& name,
              const char* hint) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) {
      pollfd p{fd, POLLOUT, 0};
      if (::poll(&p, 1, 1000) <= 0)
        throw TransportError(TransportErrorKind::Io, name + ": write timed out");
      continue;
    }
    throw TransportError(TransportErrorKind::Disconnected,
                         name + ": write failed: " + std::strerror(errno) + hint);
  }
}

std::size_t readSome(int fd, std::span<std::uint8_t> out, std::chrono::microseconds timeout,
                     const std::string& name) {
  pollfd p{fd, POLLIN, 0};
  const int ms = timeout.count() <= 0 ? 0 : static_cast<int>((timeout.count() + 999) / 1000);
  const int rc = ::poll(&p, 1, ms);
  if (rc < 0) {
    if (errno == EINTR) return 0;
    throw TransportError(TransportErrorKind::Io, name + ": poll failed: " + std::strerror(errno));
  }
  if (rc == 0) return 0;
  const ssize_t n = ::read(fd, out.data(), out.size());
  if (n > 0) return static_cast<std::size_t>(n);
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
  // readable but nothing to read: the other side hung up (USB unplug, pty master closed)
  throw TransportError(
      TransportErrorKind::Disconnected,
      name + ": device disappeared" + (n < 0 ? std::string(": ") + std::strerror(errno) : ""));
}

}  // namespace msp::detail
