// Timestamps for Betaflight SITL's fdm packets. SITL sets its clock rate from each packet alone:
// the timestamp step over the real gap since the previous packet, for steps under 20 ms. The
// stamps follow the real clock times `speed`, so SITL's clock runs evenly at `speed`. One case
// needs more: an fdm packet that SITL did not answer in time may still wait in its socket, and
// the next one then reaches it right behind, a normal step over a near-zero gap, which SITL
// would take as a clock rate in the hundreds (its firmware time then leaps by seconds and its
// receiver times out). The packet after a missed answer therefore steps the stamp by at least
// 20 ms more, which SITL leaves out of its rate estimate.
#pragma once

#include <chrono>

namespace hil {

class SitlStamps {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr double kRateSkipS = 0.025;  // above SITL's 20 ms limit for a rate update

  void start(Clock::time_point now, double speed);
  /// The timestamp for an fdm packet sent at `now`, in seconds.
  double next(Clock::time_point now);
  /// The timestamp for another packet (RC): the same clock, never the step.
  double current(Clock::time_point now);
  /// The last packet got no answer in time.
  void replyMissed() { skip_ = true; }
  /// Changes the rate from now on (after set-up at 1x, the session's speed).
  void setSpeed(Clock::time_point now, double speed) {
    current(now);
    speed_ = speed;
  }

 private:
  double stamp_s_ = 0;
  double speed_ = 1.0;
  Clock::time_point wall_{};
  bool skip_ = false;
};

}  // namespace hil
