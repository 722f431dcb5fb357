// A peer that answers MSP requests with the replies captured from Betaflight SITL, over a memory
// pipe, a TCP socket or a pseudo-terminal. It lets the client and the CLI be tested against real
// firmware bytes without the firmware.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "capture.hpp"
#include "neatpilot/msp/transport/transport.hpp"

namespace nptest {

class ReplayFc {
 public:
  explicit ReplayFc(const std::vector<CapturedExchange>& capture);

  /// Answers requests until `stop` is set or the transport disconnects. Commands the capture
  /// lacks get an error frame, as Betaflight answers unknown commands.
  void serve(msp::Transport& transport, const std::atomic<bool>& stop);

  std::atomic<int> ignore_first{0};  // requests to leave unanswered (retry tests)
  std::atomic<bool> silent{false};   // answer nothing (timeout tests)
  std::atomic<int> requests_seen{0};
  std::atomic<std::uint64_t> noise_bytes{0};  // bytes that were not part of a valid MSP frame

 private:
  std::map<std::pair<bool, std::uint16_t>, std::vector<std::uint8_t>> replies_;  // (v2?, cmd)
};

/// Runs a ReplayFc on its own thread behind a TCP listener or a pty.
class ReplayServer {
 public:
  static std::unique_ptr<ReplayServer> tcp();
  static std::unique_ptr<ReplayServer> pty();
  ~ReplayServer();
  /// The --fc address to reach it: "tcp:127.0.0.1:PORT" or "serial:/dev/pts/N".
  const std::string& address() const { return address_; }
  ReplayFc& fc() { return *fc_; }

 private:
  ReplayServer() = default;
  std::string address_;
  std::unique_ptr<ReplayFc> fc_;
  std::atomic<bool> stop_{false};
  int listen_fd_ = -1;
  int pty_master_fd_ = -1;
  std::thread thread_;
};

}  // namespace nptest
