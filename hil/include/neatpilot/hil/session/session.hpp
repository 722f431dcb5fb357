// The session loop: fixed-step physics, the FC and the pilot at their own rates (integer
// multiples of dt), in lockstep with the loopback or paced by a clock against hardware and SITL.
#pragma once

#include <atomic>
#include <cstdint>
#include <span>
#include <string>

#include "neatpilot/hil/backends/fc_backend.hpp"
#include "neatpilot/hil/pilots/pilot.hpp"
#include "neatpilot/hil/session/estimate_agreement.hpp"
#include "neatpilot/hil/session/task.hpp"
#include "neatpilot/sim/simulator.hpp"

namespace hil {

struct SessionSpec {
  double duration_s = 45;
  double pilot_hz = 100;
  double telemetry_hz = 100;
  double arm_at_s = 0.8;  // AUX1 goes high here; the throttle stays low until the FC has armed
  // flight events: thresholds the paper leaves open
  double deflection_limit_deg = 45;  // tilt
  double alignment_limit_deg = 30;   // heading away from the start heading
  // An airborne start: the airframe is held at its start pose, the FC fed that pose's sensors,
  // until the FC has armed; the episode clock starts then. Without it the quad would fall
  // while the FC calibrates and arms.
  bool hold_until_armed = false;
  // a held start fails if the FC has not armed by then: INAV SITL takes about 4 s of
  // calibration and up to 3 s of altitude settling after the first flight
  double max_arming_s = 10.0;
  // training: end the episode at the task's first failure (a touchdown, an exit from the box)
  bool end_on_crash = false;
  // compare the FC's attitude and altitude estimates with the truth while armed (fly, evaluate;
  // training leaves it off, it costs an Euler conversion per exchange)
  bool compare_estimates = false;
  double banked_deg = 15;  // tilts from here on count as banked in that comparison
};

/// One telemetry row (SI, world ENU / body FLU, degrees for angles).
struct TelemetryRow {
  double time_s;
  sim::Vec3 position_m, velocity_mps;
  double roll_deg, pitch_deg, yaw_deg;
  sim::Vec3 rates_radps;
  sim::Vec3 imu_acc_mps2, imu_gyro_radps;
  Sticks sticks;
  bool aux1_high;
  sim::MotorCommand motors;
  bool armed;
  FcMode mode;
  // the FC's own estimates as it last reported them; NaN while it has reported none
  double fc_roll_deg, fc_pitch_deg, fc_altitude_m;
  sim::Vec3 target_m;  // where the task steered the pilot at this step
};

/// One FC exchange as a flight log records it: what the FC was given and had, what it gave back,
/// and the simulator's truth at that moment.
struct FcLoopRow {
  double time_s;
  const FcSensors& sensors;
  std::span<const std::uint16_t> rc_aetr_us;  // the last RC frame sent (AUX1 at index 4)
  const FcOutput& output;
  const FcLoopDetail* detail;  // null where the backend cannot see inside the FC
  const sim::SimState& truth;
};

class TelemetrySink {
 public:
  virtual ~TelemetrySink() = default;
  virtual void record(const TelemetryRow& row) = 0;
  /// Sinks that log every FC loop (a blackbox log) say so; the session then calls
  /// recordFcLoop() after each exchange of the flight (not of a held start's wait).
  virtual bool recordsFcLoops() const { return false; }
  virtual void recordFcLoop(const FcLoopRow& /*row*/) {}
};

/// How the quad flew, whatever the task: what the tasks' scores share.
struct FlightEvents {
  std::uint32_t ground_touchdowns = 0;  // after takeoff
  std::uint32_t boundary_exits = 0;
  std::uint32_t deflection_events = 0;  // crossings of the tilt limit
  std::uint32_t alignment_events = 0;   // crossings of the heading limit
  double max_tilt_deg = 0;
  double max_impact_speed_mps = 0;  // the fastest vertical speed at a touchdown
};

// NotArmed: the FC never armed (a held start that timed out, or a flight whose FC never said
// armed); FcDisarmed: it armed, then let go by itself during the flight (failsafe, a latch).
enum class SessionEnd { Completed, Crashed, Diverged, NotArmed, FcDisarmed, LinkLost, Interrupted };
const char* sessionEndName(SessionEnd e);

struct SessionResult {
  SessionEnd end = SessionEnd::Completed;
  std::string reason;  // LinkLost: the transport's message; FcDisarmed: the FC's flags
  double flown_s = 0;  // simulated seconds (after arming for a held start)
  double wall_s = 0;
  bool was_armed = false;
  FlightEvents events;
  std::uint64_t fc_exchanges = 0;
  double exchange_hz = 0;          // achieved against a real-time FC
  double exchange_latency_ms = 0;  // mean
  double exchange_jitter_ms = 0;   // standard deviation of the exchange period
  EstimateAgreement estimates;     // with spec.compare_estimates
};

/// Flies one episode of `task` (begun here). `stop` (may be null) ends it early as Interrupted,
/// e.g. on Ctrl-C. The backend must be started; the session never stops it (the caller does,
/// on every path).
SessionResult runSession(sim::Simulator& sim, FcBackend& fc, Pilot& pilot, Task& task,
                         const SessionSpec& spec, TelemetrySink* telemetry,
                         const std::atomic<bool>* stop);

}  // namespace hil
