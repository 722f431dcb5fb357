// Transport over a file descriptor it owns: the master side of a pseudo-terminal, a pipe.
#pragma once

#include <string>

#include "neatpilot/msp/transport/transport.hpp"

namespace msp {

class FdTransport final : public Transport {
 public:
  FdTransport(int fd, std::string name);
  ~FdTransport() override;
  FdTransport(const FdTransport&) = delete;
  FdTransport& operator=(const FdTransport&) = delete;

  void write(std::span<const std::uint8_t> bytes) override;
  /// Throws TransportError(Disconnected) on end of file, EIO or a hang-up.
  std::size_t read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) override;
  std::string describe() const override { return name_; }
  int fd() const { return fd_; }

 private:
  int fd_;
  std::string name_;
};

}  // namespace msp
