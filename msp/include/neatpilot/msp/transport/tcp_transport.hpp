// TCP client transport (Betaflight SITL's MSP port, INAV SITL, the virtual FC on --tcp).
#pragma once

#include <chrono>
#include <string>

#include "neatpilot/msp/transport/transport.hpp"

namespace msp {

class TcpTransport final : public Transport {
 public:
  /// Connects with a timeout; throws TransportError(NotFound / Refused / Io) with the address.
  TcpTransport(const std::string& host, std::uint16_t port,
               std::chrono::milliseconds connect_timeout = std::chrono::milliseconds(2000));
  /// Adopts a connected socket (used by servers).
  explicit TcpTransport(int connected_fd, std::string peer);
  ~TcpTransport() override;
  TcpTransport(const TcpTransport&) = delete;
  TcpTransport& operator=(const TcpTransport&) = delete;

  void write(std::span<const std::uint8_t> bytes) override;
  std::size_t read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) override;
  std::string describe() const override { return "tcp:" + peer_; }
  /// Connects anew to the address it was given; false for an adopted socket.
  bool reopen(std::chrono::milliseconds closed_for) override;

 private:
  void connect();

  int fd_ = -1;
  std::string peer_;
  std::string host_;  // empty for an adopted socket
  std::uint16_t port_ = 0;
  std::chrono::milliseconds connect_timeout_{0};
};

}  // namespace msp
