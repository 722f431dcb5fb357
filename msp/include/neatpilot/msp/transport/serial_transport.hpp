// Serial port transport (USB VCP boards, UARTs, pseudo-terminals).
//
// Ports are opened and driven through termios so that USB boards and pseudo-terminals share one
// I/O path (libserialport refuses ptys: it needs a sysfs tty node). libserialport enumerates
// ports and supplies their USB metadata.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "neatpilot/msp/transport/transport.hpp"

namespace msp {

class SerialTransport final : public Transport {
 public:
  /// Opens 8N1 without flow control and takes an exclusive lock, so a second program cannot
  /// interleave bytes. Throws TransportError: NotFound, Busy, PermissionDenied or Io, each with a
  /// message that says what to do.
  /// Baud rates are the standard termios ones (9600 .. 4000000).
  SerialTransport(const std::string& path, int baud = 115200);
  ~SerialTransport() override;
  SerialTransport(const SerialTransport&) = delete;
  SerialTransport& operator=(const SerialTransport&) = delete;

  /// Only whole MSP frames reach an FC port: a buffer that does not start with "$M" or "$X"
  /// is refused (std::logic_error), as stray bytes can drop a board into its CLI or bootloader.
  void write(std::span<const std::uint8_t> bytes) override;
  std::size_t read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) override;
  std::string describe() const override { return "serial:" + path_; }
  bool reopen(std::chrono::milliseconds closed_for) override;

 private:
  void open();
  void close();

  int fd_ = -1;
  std::string path_;
  int baud_;
};

struct SerialPortInfo {
  std::string path;
  std::string description;
  std::string transport;  // "usb", "native", "bluetooth"
  std::optional<std::uint16_t> usb_vid;
  std::optional<std::uint16_t> usb_pid;
  std::string usb_manufacturer;
  std::string usb_product;
  std::string usb_serial;
};

/// Ports the OS knows about (libserialport's enumeration).
std::vector<SerialPortInfo> listSerialPorts();

}  // namespace msp
