#include "neatpilot/hil/backends/sitl_stamps.hpp"

namespace hil {

void SitlStamps::start(Clock::time_point now, double speed) {
  wall_ = now;
  speed_ = speed;
  skip_ = frozen_ = false;
}

double SitlStamps::current(Clock::time_point now) {
  stamp_s_ += std::chrono::duration<double>(now - wall_).count() * speed_;
  wall_ = now;
  return stamp_s_;
}

double SitlStamps::next(Clock::time_point now) {
  current(now);
  if (frozen_ || skip_) {
    stamp_s_ += kRateSkipS;
    skip_ = false;
  }
  return stamp_s_;
}

}  // namespace hil
