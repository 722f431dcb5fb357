#include "neatpilot/msp/transport/serial_transport.hpp"

#include "fd_io.hpp"

#include <fcntl.h>
#include <libserialport.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>
#include <utility>

namespace msp {
namespace {

[[noreturn]] void throwOpenError(const std::string& path, int err) {
  switch (err) {
    case ENOENT:
    case ENODEV:
    case ENXIO:
      throw TransportError(TransportErrorKind::NotFound,
                           "serial:" + path +
                               ": no such port (is the board plugged in? "
                               "`neatpilot ports` lists what is there)");
    case EACCES:
    case EPERM:
      throw TransportError(TransportErrorKind::PermissionDenied,
                           "serial:" + path +
                               ": permission denied (add yourself to the dialout "
                               "group: sudo usermod -aG dialout $USER, then log in again)");
    case EBUSY:
    case EWOULDBLOCK:
      throw TransportError(TransportErrorKind::Busy,
                           "serial:" + path +
                               ": port is busy (another program holds it: a "
                               "configurator, ModemManager or another neatpilot)");
    case ENOTTY:
      throw TransportError(TransportErrorKind::Io, "serial:" + path + ": not a serial port");
    default:
      throw TransportError(TransportErrorKind::Io,
                           "serial:" + path + ": cannot open: " + std::strerror(err));
  }
}

speed_t speedFor(int baud) {
  constexpr std::array<std::pair<int, speed_t>, 16> kSpeeds{{
      {9600, B9600},
      {19200, B19200},
      {38400, B38400},
      {57600, B57600},
      {115200, B115200},
      {230400, B230400},
      {460800, B460800},
      {500000, B500000},
      {576000, B576000},
      {921600, B921600},
      {1000000, B1000000},
      {1152000, B1152000},
      {1500000, B1500000},
      {2000000, B2000000},
      {3000000, B3000000},
      {4000000, B4000000},
  }};
  for (const auto& [rate, speed] : kSpeeds) {
    if (rate == baud) return speed;
  }
  throw TransportError(TransportErrorKind::Io, "baud rate " + std::to_string(baud) +
                                                   " is not a standard rate (use 115200)");
}

}  // namespace

SerialTransport::SerialTransport(const std::string& path, int baud) : path_(path), baud_(baud) {
  open();
}

void SerialTransport::open() {
  const speed_t speed = speedFor(baud_);
  fd_ = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throwOpenError(path_, errno);
  auto fail = [&](int err) {
    ::close(fd_);
    fd_ = -1;
    throwOpenError(path_, err);
  };
  if (!::isatty(fd_)) fail(ENOTTY);
  // an advisory lock and TIOCEXCL, so two programs never interleave bytes on one FC
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) fail(errno == EWOULDBLOCK ? EBUSY : errno);
  if (::ioctl(fd_, TIOCEXCL) != 0) fail(errno);
  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0) fail(errno);
  ::cfmakeraw(&tio);  // 8 data bits, no parity, no echo, no line discipline
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  ::cfsetispeed(&tio, speed);
  ::cfsetospeed(&tio, speed);
  if (::tcsetattr(fd_, TCSANOW, &tio) != 0) fail(errno);
  ::tcflush(fd_, TCIOFLUSH);
}

SerialTransport::~SerialTransport() {
  close();
}

void SerialTransport::close() {
  if (fd_ < 0) return;
  ::ioctl(fd_, TIOCNXCL);  // the exclusive mode outlives this fd on a tty others keep open
  ::close(fd_);
  fd_ = -1;
}

// closed at once, so that the kernel can give a re-enumerated board its old device name
bool SerialTransport::reopen(std::chrono::milliseconds closed_for) {
  close();
  std::this_thread::sleep_for(closed_for);
  open();
  return true;
}

void SerialTransport::write(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) return;
  if (bytes.size() < 3 || bytes[0] != '$' || (bytes[1] != 'M' && bytes[1] != 'X')) {
    throw std::logic_error("refusing to write non-MSP bytes to " + describe());
  }
  detail::writeAll(fd_, bytes, describe(), " (device unplugged?)");
}

std::size_t SerialTransport::read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) {
  return detail::readSome(fd_, out, timeout, describe());
}

std::vector<SerialPortInfo> listSerialPorts() {
  std::vector<SerialPortInfo> result;
  sp_port** ports = nullptr;
  if (sp_list_ports(&ports) != SP_OK) return result;
  for (sp_port** p = ports; *p; ++p) {
    SerialPortInfo info;
    info.path = sp_get_port_name(*p);
    if (const char* d = sp_get_port_description(*p)) info.description = d;
    switch (sp_get_port_transport(*p)) {
      case SP_TRANSPORT_USB: {
        info.transport = "usb";
        int vid = 0, pid = 0;
        if (sp_get_port_usb_vid_pid(*p, &vid, &pid) == SP_OK) {
          info.usb_vid = static_cast<std::uint16_t>(vid);
          info.usb_pid = static_cast<std::uint16_t>(pid);
        }
        if (const char* s = sp_get_port_usb_manufacturer(*p)) info.usb_manufacturer = s;
        if (const char* s = sp_get_port_usb_product(*p)) info.usb_product = s;
        if (const char* s = sp_get_port_usb_serial(*p)) info.usb_serial = s;
        break;
      }
      case SP_TRANSPORT_BLUETOOTH:
        info.transport = "bluetooth";
        break;
      default:
        info.transport = "native";
        break;
    }
    result.push_back(std::move(info));
  }
  sp_free_port_list(ports);
  return result;
}

}  // namespace msp
