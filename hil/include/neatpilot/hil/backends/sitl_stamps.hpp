// Timestamps for Betaflight SITL's fdm packets. SITL sets its clock rate from each packet alone,
// as the timestamp step over the real gap since the previous packet, and only for steps under
// 20 ms; larger steps leave the rate as it was. A packet that reaches SITL right behind another
// (SITL stalled, then read both) gives a normal step over a near-zero gap: SITL takes that as a
// clock rate in the hundreds, its firmware time leaps by seconds, and its receiver times out
// (seen on an idle machine at 1x: a 5.6 s leap, then an RX failsafe).
//
// So the stamps work in two ways. While SITL must learn a rate (any speed but 1x) they follow
// the real clock times the speed, and the packet after one that SITL did not answer in time
// steps 25 ms further, out of the estimate. During set-up and at 1x every packet steps 25 ms:
// SITL never updates its rate, which a fresh SITL starts at 1, and its clock runs at real time
// whatever the gaps. A SITL flown at another speed keeps that rate: start it afresh for 1x.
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
  /// From now on, the session's speed: at exactly 1, SITL's rate is left as set-up made it.
  void setSpeed(Clock::time_point now, double speed) {
    current(now);
    speed_ = speed;
    frozen_ = speed == 1.0;
  }
  bool rateFrozen() const { return frozen_; }

 private:
  double stamp_s_ = 0;
  double speed_ = 1.0;
  Clock::time_point wall_{};
  bool skip_ = false;
  bool frozen_ = false;
};

}  // namespace hil
