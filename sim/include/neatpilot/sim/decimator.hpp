// Runs something every n-th step by counting down, as a division per step shows in the closed
// loop: the session's pilot, FC and telemetry clocks, the IMU's sample rate and bias walk.
#pragma once

namespace sim {

class Decimator {
 public:
  Decimator() = default;
  /// True on tick `first`, then every `every` ticks after it.
  explicit Decimator(int every, int first = 1) : every_(every), left_(first) {}
  bool tick() {
    if (--left_ > 0) return false;
    left_ = every_;
    return true;
  }
  int every() const { return every_; }

 private:
  int every_ = 1;
  int left_ = 1;
};

}  // namespace sim
