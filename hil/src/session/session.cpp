#include "neatpilot/hil/session/session.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <thread>

#include "neatpilot/sim/decimator.hpp"
#include "neatpilot/sim/imu_average.hpp"
#include "neatpilot/sim/units.hpp"

namespace hil {
namespace {

using sim::kRadToDeg;

int decimation(double rate_hz, double dt_s, const char* what) {
  const double ratio = 1.0 / (rate_hz * dt_s);
  const int n = static_cast<int>(std::lround(ratio));
  if (n < 1 || std::abs(ratio - n) > 1e-6) {
    throw std::invalid_argument(std::string(what) +
                                " must be an integer fraction of the physics rate");
  }
  return n;
}

std::uint16_t us(double v) {
  return static_cast<std::uint16_t>(std::lround(std::clamp(v, 1000.0, 2000.0)));
}

std::array<std::uint16_t, 8> rcFrame(const Sticks& sticks, double throttle, bool aux1, bool aux2) {
  return {us(sticks.roll_us),
          us(sticks.pitch_us),
          us(throttle),
          us(sticks.yaw_us),
          static_cast<std::uint16_t>(aux1 ? 2000 : 1000),
          static_cast<std::uint16_t>(aux2 ? 2000 : 1000),
          1000,
          1000};
}

using sim::Decimator;  // true on steps 0, n, 2n, ...

// Real time: the simulated clock may not run ahead of the wall clock times the backend's speed.
// Called only before a step that talks to the FC, as the steps between need no pacing.
void sleepUntilDue(std::chrono::steady_clock::time_point wall_start, double t_s, double speed) {
  using clock = std::chrono::steady_clock;
  std::this_thread::sleep_until(wall_start + std::chrono::duration_cast<clock::duration>(
                                                 std::chrono::duration<double>(t_s / speed)));
}

// Feeds the FC the start pose's sensors, the airframe held still, until it arms. Returns false
// when it has not armed within max_arming_s.
bool holdUntilArmed(const sim::Simulator& sim, FcBackend& fc, const SessionSpec& spec, int fc_every,
                    int pilot_every, SessionResult& result, const std::atomic<bool>* stop) {
  using clock = std::chrono::steady_clock;
  const double dt = sim.model().dt_s;
  const auto& s = sim.state();
  const FcSensors sensors{s.imu.sample,        s.attitude,   s.position_m.z(),
                          s.battery.voltage_v, s.position_m, s.velocity_mps};
  const auto steps = static_cast<std::uint64_t>(std::llround(spec.max_arming_s / dt));
  const auto wall_start = clock::now();
  FcOutput out{};
  Decimator pilot_clock(pilot_every), fc_clock(fc_every);
  for (std::uint64_t k = 0; k < steps; ++k) {
    if (stop && stop->load(std::memory_order_relaxed)) return false;
    const double t = static_cast<double>(k) * dt;
    const bool pilot_due = pilot_clock.tick();
    const bool fc_due = fc_clock.tick();
    if (!fc.lockstep() && (pilot_due || fc_due)) sleepUntilDue(wall_start, t, fc.speed());
    if (pilot_due) {
      fc.sendRc(rcFrame(Sticks{}, 1000.0, t >= spec.arm_at_s && fc.mayRaiseArmSwitch(), false));
    }
    if (fc_due) {
      out = fc.exchange(sensors);
      ++result.fc_exchanges;
      if (out.armed) return true;
    }
  }
  return false;
}

// an FC that stopped answering lost the link; a wait the user stopped is an interruption
void endOnClientError(const msp::ClientError& e, SessionResult& result) {
  const bool stopped = e.kind() == msp::ClientError::Kind::Interrupted;
  result.end = stopped ? SessionEnd::Interrupted : SessionEnd::LinkLost;
  result.reason = stopped ? "stopped by the user" : e.what();
}

}  // namespace

const char* sessionEndName(SessionEnd e) {
  switch (e) {
    case SessionEnd::Completed:
      return "completed";
    case SessionEnd::Crashed:
      return "crashed";
    case SessionEnd::Diverged:
      return "diverged";
    case SessionEnd::NotArmed:
      return "not armed";
    case SessionEnd::FcDisarmed:
      return "fc disarmed";
    case SessionEnd::LinkLost:
      return "link lost";
    case SessionEnd::Interrupted:
      return "interrupted";
  }
  return "?";
}

SessionResult runSession(sim::Simulator& sim, FcBackend& fc, Pilot& pilot, Task& task,
                         const SessionSpec& spec, TelemetrySink* telemetry,
                         const std::atomic<bool>* stop) {
  using clock = std::chrono::steady_clock;
  const double dt = sim.model().dt_s;
  const int fc_every = decimation(1.0 / fc.periodS(), dt, "the FC period");
  const int pilot_every = decimation(spec.pilot_hz, dt, "the pilot rate");
  const int telemetry_every = decimation(spec.telemetry_hz, dt, "the telemetry rate");
  const auto steps = static_cast<std::uint64_t>(std::llround(spec.duration_s / dt));
  // distances count from 5 s after the FC armed (a real FC may take seconds to let it), or
  // from the start of a held start's clock; never before arming
  constexpr double kSettleS = 5.0;
  double settle_s = spec.hold_until_armed ? 0.0 : std::numeric_limits<double>::infinity();
  const double cos_alignment = std::cos(spec.alignment_limit_deg / kRadToDeg);
  const double cos_deflection = std::cos(spec.deflection_limit_deg / kRadToDeg);
  double min_up_z = 1.0;

  SessionResult result;
  pilot.reset();
  task.begin(sim.state());
  FcOutput out{};
  Sticks sticks{};
  bool aux1 = false;
  bool tilted = false, misaligned = false;
  double period_sum = 0, period_sq = 0, latency_sum = 0;
  EstimateComparer estimates(spec.banked_deg);
  double fc_roll_deg = std::nan(""), fc_pitch_deg = std::nan(""), fc_altitude_m = std::nan("");
  if (spec.hold_until_armed) {
    bool armed = false;
    try {
      armed = holdUntilArmed(sim, fc, spec, fc_every, pilot_every, result, stop);
    } catch (const msp::TransportError& e) {
      result.end = SessionEnd::LinkLost;
      result.reason = e.what();
      return result;
    } catch (const msp::ClientError& e) {
      endOnClientError(e, result);
      return result;
    }
    if (!armed) {
      const bool stopped = stop && stop->load(std::memory_order_relaxed);
      result.end = stopped ? SessionEnd::Interrupted : SessionEnd::NotArmed;
      result.reason = stopped ? "stopped by the user" : "the FC did not arm at the start pose";
      if (!stopped && !fc.armingBlockers().empty()) {
        result.reason += " (blocked by " + fc.armingBlockers() + ")";
      }
      return result;
    }
    out.armed = true;
    result.was_armed = true;
  }
  const auto wall_start = clock::now();
  auto last_exchange = wall_start;
  Decimator pilot_clock(pilot_every), fc_clock(fc_every), telemetry_clock(telemetry_every);
  // an FC that reads every 5 ms or slower (a board at 100 Hz) gets the accelerometer's mean over
  // its period: the last 1 kHz sample's spread keeps INAV's gravity calibration from ending. At
  // 500 Hz (SITL) it gets the last sample: with the mean, INAV's altitude estimate leaned on the
  // biased accelerometer and took over 10 s to settle on the ground after a flight
  const bool average_imu = fc_every >= 5;
  sim::ImuAverage imu_average;

  for (std::uint64_t k = 0; k < steps; ++k) {
    if (stop && stop->load(std::memory_order_relaxed)) {
      result.end = SessionEnd::Interrupted;
      result.reason = "stopped by the user";
      break;
    }
    const auto& s = sim.state();
    const double t = static_cast<double>(k) * dt;
    const bool pilot_due = pilot_clock.tick();
    const bool fc_due = fc_clock.tick();
    const bool telemetry_due = telemetry_clock.tick();
    if (!fc.lockstep() && (pilot_due || fc_due)) sleepUntilDue(wall_start, t, fc.speed());
    try {
      if (pilot_due) {
        PilotInput in{t, &s.imu.sample, &s, task.target()};
        sticks = pilot.act(in);
        // once armed AUX1 stays high until the task lowers it; before, it rises when the FC
        // can take it
        aux1 = task.armSwitchHigh() &&
               (out.armed || result.was_armed || (t >= spec.arm_at_s && fc.mayRaiseArmSwitch()));
        // arming needs the throttle low: the pilot gets it once the FC says it is armed
        const double throttle = out.armed ? sticks.throttle_us : 1000.0;
        // AUX2 hands the sticks to a network in the firmware, once armed (it sets the throttle)
        fc.sendRc(rcFrame(sticks, throttle, aux1, sticks.firmware_network && out.armed));
      }
      if (fc_due) {
        FcSensors sensors{average_imu ? imu_average.take(s.imu.sample) : s.imu.sample,
                          s.attitude,
                          s.position_m.z(),
                          s.battery.voltage_v,
                          s.position_m,
                          s.velocity_mps};
        if (fc.lockstep()) {
          out = fc.exchange(sensors);  // no clock reads: in lockstep time is the step count
        } else {
          const auto before = clock::now();
          out = fc.exchange(sensors);
          const auto after = clock::now();
          const double period = std::chrono::duration<double>(before - last_exchange).count();
          if (result.fc_exchanges > 0) {
            period_sum += period;
            period_sq += period * period;
          }
          latency_sum += std::chrono::duration<double, std::milli>(after - before).count();
          last_exchange = before;
        }
        ++result.fc_exchanges;
        if (spec.compare_estimates) estimates.add(s, out);
        if (out.has_attitude_estimate) {
          fc_roll_deg = out.estimate_roll_deg;
          fc_pitch_deg = out.estimate_pitch_deg;
        }
        if (out.has_altitude_estimate) fc_altitude_m = out.estimate_altitude_m;
        if (result.was_armed && !out.armed && task.armSwitchHigh()) {
          // the FC let go by itself: the rest of the flight would be a fall, not the pilot's
          const std::string why = fc.disarmReason();
          result.end = SessionEnd::FcDisarmed;
          result.reason = why.empty() ? "the FC disarmed during the flight" : why;
          result.flown_s = s.time_s;
          break;
        }
        if (out.armed && !result.was_armed && !spec.hold_until_armed) settle_s = t + kSettleS;
        result.was_armed = result.was_armed || out.armed;
      }
    } catch (const msp::TransportError& e) {
      result.end = SessionEnd::LinkLost;
      result.reason = e.what();
      break;
    } catch (const msp::ClientError& e) {
      endOnClientError(e, result);
      break;
    }

    sim.step(out.motors);
    const auto& n = sim.state();
    if (average_imu) imu_average.add(n.imu.sample);
    result.flown_s = n.time_s;
    if (n.diverged) {
      result.end = SessionEnd::Diverged;
      result.reason = "the physics diverged";
      break;
    }

    // episode events, from the body's up and nose axes in the world (the rotation matrix's third
    // and first columns): tilt and heading are compared as cosines, the heading with the start
    // heading (east), so no acos, atan2 or hypot per step
    const double qw = n.attitude.w(), qx = n.attitude.x(), qy = n.attitude.y(), qz = n.attitude.z();
    const double up_z = 1.0 - 2.0 * (qx * qx + qy * qy);
    min_up_z = std::min(min_up_z, up_z);
    const bool now_tilted = up_z < cos_deflection;
    if (now_tilted && !tilted) ++result.events.deflection_events;
    tilted = now_tilted;
    const sim::Vec3 nose(1.0 - 2.0 * (qy * qy + qz * qz), 2.0 * (qx * qy + qw * qz),
                         2.0 * (qx * qz - qw * qy));
    const double horizontal_sq = nose.x() * nose.x() + nose.y() * nose.y();
    const bool now_misaligned =
        nose.x() < 0 || nose.x() * nose.x() < cos_alignment * cos_alignment * horizontal_sq;
    if (now_misaligned && !misaligned) ++result.events.alignment_events;
    misaligned = now_misaligned;
    const TaskVerdict verdict = task.onStep({n.time_s, dt, n, out.armed, n.time_s >= settle_s});
    const bool failed = verdict == TaskVerdict::Failed && spec.end_on_crash;
    const bool ends = failed || verdict == TaskVerdict::Done;
    if (telemetry && (ends || telemetry_due)) {
      const auto e = sim::eulerFromQuat(n.attitude);
      telemetry->record({n.time_s, n.position_m, n.velocity_mps, e.roll_rad * kRadToDeg,
                         e.pitch_rad * kRadToDeg, e.yaw_rad * kRadToDeg, n.angular_velocity_radps,
                         n.imu.sample.specific_force_mps2, n.imu.sample.gyro_radps, sticks, aux1,
                         out.motors, out.armed, out.mode, fc_roll_deg, fc_pitch_deg, fc_altitude_m,
                         task.target()});
    }
    if (failed) {
      result.end = SessionEnd::Crashed;
      result.reason = task.failure();
    }
    if (ends) break;
  }
  if (result.end == SessionEnd::Completed && !result.was_armed) {
    result.end = SessionEnd::NotArmed;
    char why[96];
    std::snprintf(why, sizeof why, "the FC never armed (AUX1 allowed from %.1f s on)",
                  spec.arm_at_s);
    result.reason = why;
    if (!fc.armingBlockers().empty()) result.reason += "; blocked by " + fc.armingBlockers();
  }
  const auto& fin = sim.state();
  result.events.max_tilt_deg = std::acos(std::clamp(min_up_z, -1.0, 1.0)) * kRadToDeg;
  result.events.ground_touchdowns = fin.events.ground_touchdowns;
  result.events.boundary_exits = fin.events.boundary_exits;
  result.events.max_impact_speed_mps = fin.events.max_impact_speed_mps;
  result.estimates = estimates.result();
  result.wall_s = std::chrono::duration<double>(clock::now() - wall_start).count();
  if (!fc.lockstep() && result.fc_exchanges > 1) {
    const double n = static_cast<double>(result.fc_exchanges - 1);
    const double mean = period_sum / n;
    result.exchange_hz = mean > 0 ? 1.0 / mean : 0;
    result.exchange_jitter_ms = std::sqrt(std::max(0.0, period_sq / n - mean * mean)) * 1e3;
    result.exchange_latency_ms = latency_sum / static_cast<double>(result.fc_exchanges);
  }
  return result;
}

}  // namespace hil
