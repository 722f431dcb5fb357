// The in-process loopback: a transport whose writes go straight into a VirtualFc and whose reads
// return the FC's replies. Real MSP frames both ways, no threads, no copies beyond the frames.
#pragma once

#include <array>

#include "neatpilot/hil/fc/virtual_fc.hpp"
#include "neatpilot/msp/transport/transport.hpp"

namespace hil {

class LoopbackLink final : public msp::Transport {
 public:
  explicit LoopbackLink(VirtualFc& fc) : fc_(fc) {}
  void write(std::span<const std::uint8_t> bytes) override { fc_.receive(bytes, replies_); }
  std::size_t read(std::span<std::uint8_t> out, std::chrono::microseconds) override {
    return replies_.take(out);
  }
  std::string describe() const override { return "loopback"; }

 private:
  // the FC's replies, waiting for the host to read them
  class ReplyQueue final : public msp::Transport {
   public:
    void write(std::span<const std::uint8_t> bytes) override;
    std::size_t read(std::span<std::uint8_t> out, std::chrono::microseconds) override {
      return take(out);
    }
    std::string describe() const override { return "loopback replies"; }
    std::size_t take(std::span<std::uint8_t> out);

   private:
    std::array<std::uint8_t, 16384> buf_{};
    std::size_t head_ = 0, tail_ = 0;
  };

  VirtualFc& fc_;
  ReplyQueue replies_;
};

}  // namespace hil
