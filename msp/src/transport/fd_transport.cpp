#include "neatpilot/msp/transport/fd_transport.hpp"

#include "fd_io.hpp"

#include <unistd.h>

namespace msp {

FdTransport::FdTransport(int fd, std::string name) : fd_(fd), name_(std::move(name)) {}

FdTransport::~FdTransport() {
  if (fd_ >= 0) ::close(fd_);
}

void FdTransport::write(std::span<const std::uint8_t> bytes) {
  detail::writeAll(fd_, bytes, name_);
}

std::size_t FdTransport::read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) {
  return detail::readSome(fd_, out, timeout, name_);
}

}  // namespace msp
