// A pseudo-terminal whose bytes are relayed to and from a TCP port on 127.0.0.1, so that a test
// can drive firmware that serves MSP over TCP (INAV SITL) through neatpilot's serial path, the
// one a USB board uses. When the firmware closes its port (INAV SITL re-executes itself on
// MSP_REBOOT) the bridge drops the device's bytes and connects again once the port is back, as
// a USB board's port comes back after its reboot.
#pragma once

#include <atomic>
#include <string>
#include <thread>

namespace nptest {

class PtyTcpBridge {
 public:
  /// Opens the pseudo-terminal and connects to the port; throws std::runtime_error if either fails.
  explicit PtyTcpBridge(int port);
  ~PtyTcpBridge();
  PtyTcpBridge(const PtyTcpBridge&) = delete;
  PtyTcpBridge& operator=(const PtyTcpBridge&) = delete;

  /// The device to open, /dev/pts/N.
  const std::string& devicePath() const { return device_; }
  /// Bytes relayed from the device to the port so far.
  std::uint64_t bytesToPort() const { return to_port_.load(); }
  /// How often the port closed and was connected again.
  int reconnects() const { return reconnects_.load(); }

 private:
  void relay();
  bool connectToPort();

  int port_;
  int master_ = -1;
  int socket_ = -1;
  std::string device_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> to_port_{0};
  std::atomic<int> reconnects_{0};
  std::thread thread_;
};

}  // namespace nptest
