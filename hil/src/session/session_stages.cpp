#include "neatpilot/hil/session/session_stages.hpp"

#include <algorithm>
#include <cmath>

#include "neatpilot/hil/session/session.hpp"
#include "neatpilot/sim/units.hpp"

namespace hil {
namespace {

std::uint16_t us(double v) {
  return static_cast<std::uint16_t>(std::lround(std::clamp(v, 1000.0, 2000.0)));
}

}  // namespace

std::array<std::uint16_t, 8> rcFrame(const Sticks& sticks, double throttle_us, bool aux1,
                                     bool aux2) {
  return {us(sticks.roll_us),
          us(sticks.pitch_us),
          us(throttle_us),
          us(sticks.yaw_us),
          static_cast<std::uint16_t>(aux1 ? 2000 : 1000),
          static_cast<std::uint16_t>(aux2 ? 2000 : 1000),
          1000,
          1000};
}

FlightEventTracker::FlightEventTracker(double deflection_limit_deg, double alignment_limit_deg)
    : cos_deflection_(std::cos(deflection_limit_deg / sim::kRadToDeg)),
      cos_alignment_(std::cos(alignment_limit_deg / sim::kRadToDeg)) {}

void FlightEventTracker::add(const sim::Quat& attitude) {
  const double qw = attitude.w(), qx = attitude.x(), qy = attitude.y(), qz = attitude.z();
  const double up_z = 1.0 - 2.0 * (qx * qx + qy * qy);
  min_up_z_ = std::min(min_up_z_, up_z);
  const bool tilted = up_z < cos_deflection_;
  if (tilted && !tilted_) ++deflections_;
  tilted_ = tilted;
  const sim::Vec3 nose(1.0 - 2.0 * (qy * qy + qz * qz), 2.0 * (qx * qy + qw * qz),
                       2.0 * (qx * qz - qw * qy));
  const double horizontal_sq = nose.x() * nose.x() + nose.y() * nose.y();
  const bool misaligned =
      nose.x() < 0 || nose.x() * nose.x() < cos_alignment_ * cos_alignment_ * horizontal_sq;
  if (misaligned && !misaligned_) ++alignments_;
  misaligned_ = misaligned;
}

void FlightEventTracker::fill(FlightEvents& events) const {
  events.deflection_events = deflections_;
  events.alignment_events = alignments_;
  events.max_tilt_deg = std::acos(std::clamp(min_up_z_, -1.0, 1.0)) * sim::kRadToDeg;
}

void ExchangeTiming::add(double period_s, double latency_ms) {
  if (exchanges_ > 0) {
    period_sum_ += period_s;
    period_sq_ += period_s * period_s;
  }
  latency_sum_ += latency_ms;
  ++exchanges_;
}

void ExchangeTiming::fill(SessionResult& result) const {
  if (exchanges_ < 2) return;
  const double n = static_cast<double>(exchanges_ - 1);
  const double mean = period_sum_ / n;
  result.exchange_hz = mean > 0 ? 1.0 / mean : 0;
  result.exchange_jitter_ms = std::sqrt(std::max(0.0, period_sq_ / n - mean * mean)) * 1e3;
  result.exchange_latency_ms = latency_sum_ / static_cast<double>(exchanges_);
}

}  // namespace hil
