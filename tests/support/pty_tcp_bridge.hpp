// A pseudo-terminal whose bytes are relayed to and from a TCP port on 127.0.0.1, so that a test
// can drive firmware that serves MSP over TCP (INAV SITL) through neatpilot's serial path, the
// one a USB board uses.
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

 private:
  void relay();

  int master_ = -1;
  int socket_ = -1;
  std::string device_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> to_port_{0};
  std::thread thread_;
};

}  // namespace nptest
