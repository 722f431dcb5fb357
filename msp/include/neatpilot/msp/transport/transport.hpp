// Byte transports under the MSP client. They only move bytes; framing is the decoder's job.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

namespace msp {

enum class TransportErrorKind : std::uint8_t {
  NotFound,          ///< no such device or host
  Busy,              ///< the port is held by another process
  PermissionDenied,  ///< the user may not open it (dialout group?)
  Refused,           ///< nothing listens at that TCP address
  Disconnected,      ///< the peer went away
  Io,                ///< anything else the OS reported
};

class TransportError : public std::runtime_error {
 public:
  TransportError(TransportErrorKind kind, const std::string& what)
      : std::runtime_error(what), kind_(kind) {}
  TransportErrorKind kind() const { return kind_; }

 private:
  TransportErrorKind kind_;
};

class Transport {
 public:
  virtual ~Transport() = default;
  /// Writes all bytes or throws TransportError.
  virtual void write(std::span<const std::uint8_t> bytes) = 0;
  /// Waits up to `timeout` for at least one byte; returns how many were read, 0 on timeout.
  /// Throws TransportError(Disconnected) once the peer is gone.
  virtual std::size_t read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) = 0;
  /// "serial:/dev/ttyACM0", "tcp:127.0.0.1:5761", "memory"
  virtual std::string describe() const = 0;
  /// Closes the port, waits `closed_for` and opens the same address again, for an FC that
  /// rebooted (a USB board drops its port and enumerates anew; a SITL closes its sockets).
  /// Returns false, doing nothing, where the transport cannot be opened again; throws
  /// TransportError as opening does, leaving the transport closed until the next reopen.
  virtual bool reopen(std::chrono::milliseconds closed_for) {
    (void)closed_for;
    return false;
  }
};

}  // namespace msp
