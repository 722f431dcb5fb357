// The session loop's stages that keep state of their own, each testable alone. The loop
// (session.cpp) runs, per physics step: pilot (sticks to the FC at the pilot's rate), FC
// exchange (sensors out, motors in at the FC's rate), physics (one fixed step), events (the
// tilt and heading limits), task (its verdict) and telemetry (a row at the telemetry rate).
#pragma once

#include <array>
#include <cstdint>

#include "neatpilot/hil/pilots/pilot.hpp"
#include "neatpilot/sim/frames.hpp"

namespace hil {

struct FlightEvents;
struct SessionResult;

/// pilot: the RC frame the FC gets, AETR order, AUX1 (arm) and AUX2 (a network in the
/// firmware takes the sticks) high or low; values clamped to 1000..2000 us.
std::array<std::uint16_t, 8> rcFrame(const Sticks& sticks, double throttle_us, bool aux1,
                                     bool aux2);

/// events: crossings of the tilt and heading limits and the largest tilt, from the body's up
/// and nose axes in the world (the rotation matrix's third and first columns). Tilt and heading
/// are compared as cosines, the heading with the start heading (east), so that a step needs no
/// acos, atan2 or hypot.
class FlightEventTracker {
 public:
  FlightEventTracker(double deflection_limit_deg, double alignment_limit_deg);
  void add(const sim::Quat& attitude);
  /// deflection_events, alignment_events and max_tilt_deg
  void fill(FlightEvents& events) const;

 private:
  double cos_deflection_, cos_alignment_;
  double min_up_z_ = 1.0;
  bool tilted_ = false, misaligned_ = false;
  std::uint32_t deflections_ = 0, alignments_ = 0;
};

/// FC exchange against a real-time FC: the achieved exchange rate, its jitter and latency.
class ExchangeTiming {
 public:
  /// One exchange: seconds since the previous one began (not counted for the first) and how
  /// long it took.
  void add(double period_s, double latency_ms);
  /// exchange_hz, exchange_jitter_ms and exchange_latency_ms, once there were two exchanges
  void fill(SessionResult& result) const;

 private:
  std::uint64_t exchanges_ = 0;
  double period_sum_ = 0, period_sq_ = 0, latency_sum_ = 0;
};

}  // namespace hil
