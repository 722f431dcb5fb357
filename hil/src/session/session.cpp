#include "neatpilot/hil/session/session.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <thread>

#include "neatpilot/hil/session/session_stages.hpp"
#include "neatpilot/sim/decimator.hpp"
#include "neatpilot/sim/sensors/imu_average.hpp"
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

namespace {

// One episode's loop: the stages of a physics step over the episode's own state.
class SessionLoop {
 public:
  SessionLoop(sim::Simulator& sim, FcBackend& fc, Pilot& pilot, Task& task, const SessionSpec& spec,
              TelemetrySink* telemetry, const std::atomic<bool>* stop)
      : sim_(sim),
        fc_(fc),
        pilot_(pilot),
        task_(task),
        spec_(spec),
        telemetry_(telemetry),
        fc_loops_(telemetry != nullptr && telemetry->recordsFcLoops()),
        stop_(stop),
        dt_(sim.model().dt_s),
        fc_every_(decimation(1.0 / fc.periodS(), dt_, "the FC period")),
        pilot_every_(decimation(spec.pilot_hz, dt_, "the pilot rate")),
        telemetry_every_(decimation(spec.telemetry_hz, dt_, "the telemetry rate")),
        // an FC that reads every 5 ms or slower (a board at 100 Hz) gets the accelerometer's
        // mean over its period: the last 1 kHz sample's spread keeps INAV's gravity calibration
        // from ending. At 500 Hz (SITL) it gets the last sample: with the mean, INAV's altitude
        // estimate leaned on the biased accelerometer and took over 10 s to settle on the
        // ground after a flight
        average_imu_(fc_every_ >= 5),
        events_(spec.deflection_limit_deg, spec.alignment_limit_deg),
        estimates_(spec.banked_deg) {}

  SessionResult run() {
    pilot_.reset();
    task_.begin(sim_.state());
    if (spec_.hold_until_armed && !armAtStartPose()) return result_;
    wall_start_ = last_exchange_ = clock::now();
    Decimator pilot_clock(pilot_every_), fc_clock(fc_every_), telemetry_clock(telemetry_every_);
    const auto steps = static_cast<std::uint64_t>(std::llround(spec_.duration_s / dt_));
    for (std::uint64_t k = 0; k < steps; ++k) {
      if (stop_ && stop_->load(std::memory_order_relaxed)) {
        end(SessionEnd::Interrupted, "stopped by the user");
        break;
      }
      const double t = static_cast<double>(k) * dt_;
      const bool pilot_due = pilot_clock.tick();
      const bool fc_due = fc_clock.tick();
      const bool telemetry_due = telemetry_clock.tick();
      if (!fc_.lockstep() && (pilot_due || fc_due)) sleepUntilDue(wall_start_, t, fc_.speed());
      if (!talkToFc(t, pilot_due, fc_due)) break;
      if (!stepPhysics()) break;
      if (!judge(telemetry_due)) break;
    }
    finish();
    return result_;
  }

 private:
  using clock = std::chrono::steady_clock;

  // a held start: the airframe still at its start pose until the FC has armed
  bool armAtStartPose() {
    bool armed = false;
    const bool linked = talking([&] {
      armed = holdUntilArmed(sim_, fc_, spec_, fc_every_, pilot_every_, result_, stop_);
      return true;
    });
    if (!linked) return false;
    if (!armed) {
      const bool stopped = stop_ && stop_->load(std::memory_order_relaxed);
      end(stopped ? SessionEnd::Interrupted : SessionEnd::NotArmed,
          stopped ? "stopped by the user" : "the FC did not arm at the start pose");
      if (!stopped && !fc_.armingBlockers().empty()) {
        result_.reason += " (blocked by " + fc_.armingBlockers() + ")";
      }
      return false;
    }
    out_.armed = true;
    result_.was_armed = true;
    // distances count from the start of a held start's clock
    settle_s_ = 0.0;
    return true;
  }

  // the pilot and FC exchange stages; false ends the flight (the link or the FC let go)
  bool talkToFc(double t, bool pilot_due, bool fc_due) {
    return talking([&] {
      if (pilot_due) sendSticks(t);
      return fc_due ? exchange(t) : true;
    });
  }

  // runs a talk with the FC; a link that failed ends the flight: an FC that stopped answering
  // lost the link, a wait the user stopped is an interruption
  template <class Talk>
  bool talking(Talk talk) {
    try {
      return talk();
    } catch (const msp::TransportError& e) {
      end(SessionEnd::LinkLost, e.what());
    } catch (const msp::ClientError& e) {
      const bool stopped = e.kind() == msp::ClientError::Kind::Interrupted;
      end(stopped ? SessionEnd::Interrupted : SessionEnd::LinkLost,
          stopped ? "stopped by the user" : e.what());
    }
    return false;
  }

  void sendSticks(double t) {
    const auto& s = sim_.state();
    PilotInput in{t, &s.imu.sample, &s, task_.target()};
    sticks_ = pilot_.act(in);
    // once armed AUX1 stays high until the task lowers it; before, it rises when the FC can
    // take it
    aux1_ = task_.armSwitchHigh() &&
            (out_.armed || result_.was_armed || (t >= spec_.arm_at_s && fc_.mayRaiseArmSwitch()));
    // arming needs the throttle low: the pilot gets it once the FC says it is armed
    const double throttle = out_.armed ? sticks_.throttle_us : 1000.0;
    // AUX2 hands the sticks to a network in the firmware, once armed (it sets the throttle)
    rc_sent_ = rcFrame(sticks_, throttle, aux1_, sticks_.firmware_network && out_.armed);
    fc_.sendRc(rc_sent_);
  }

  bool exchange(double t) {
    const auto& s = sim_.state();
    const FcSensors sensors{average_imu_ ? imu_average_.take(s.imu.sample) : s.imu.sample,
                            s.attitude,
                            s.position_m.z(),
                            s.battery.voltage_v,
                            s.position_m,
                            s.velocity_mps};
    if (fc_.lockstep()) {
      out_ = fc_.exchange(sensors);  // no clock reads: in lockstep time is the step count
    } else {
      const auto before = clock::now();
      out_ = fc_.exchange(sensors);
      const auto after = clock::now();
      timing_.add(std::chrono::duration<double>(before - last_exchange_).count(),
                  std::chrono::duration<double, std::milli>(after - before).count());
      last_exchange_ = before;
    }
    ++result_.fc_exchanges;
    if (fc_loops_) telemetry_->recordFcLoop({t, sensors, rc_sent_, out_, fc_.loopDetail(), s});
    if (spec_.compare_estimates) estimates_.add(s, out_);
    if (out_.has_attitude_estimate) {
      fc_roll_deg_ = out_.estimate_roll_deg;
      fc_pitch_deg_ = out_.estimate_pitch_deg;
    }
    if (out_.has_altitude_estimate) fc_altitude_m_ = out_.estimate_altitude_m;
    if (result_.was_armed && !out_.armed && task_.armSwitchHigh()) {
      // the FC let go by itself: the rest of the flight would be a fall, not the pilot's
      const std::string why = fc_.disarmReason();
      end(SessionEnd::FcDisarmed, why.empty() ? "the FC disarmed during the flight" : why);
      result_.flown_s = s.time_s;
      return false;
    }
    // distances count from 5 s after the FC armed (a real FC may take seconds to let it)
    if (out_.armed && !result_.was_armed && !spec_.hold_until_armed) settle_s_ = t + kSettleS;
    result_.was_armed = result_.was_armed || out_.armed;
    return true;
  }

  bool stepPhysics() {
    sim_.step(out_.motors);
    const auto& n = sim_.state();
    if (average_imu_) imu_average_.add(n.imu.sample);
    result_.flown_s = n.time_s;
    if (n.diverged) {
      end(SessionEnd::Diverged, "the physics diverged");
      return false;
    }
    events_.add(n.attitude);
    return true;
  }

  // the task's verdict on the step, and its telemetry row; false ends the flight
  bool judge(bool telemetry_due) {
    const auto& n = sim_.state();
    const TaskVerdict verdict = task_.onStep({n.time_s, dt_, n, out_.armed, n.time_s >= settle_s_});
    const bool failed = verdict == TaskVerdict::Failed && spec_.end_on_crash;
    const bool ends = failed || verdict == TaskVerdict::Done;
    if (telemetry_ && (ends || telemetry_due)) recordTelemetry();
    if (failed) end(SessionEnd::Crashed, task_.failure());
    return !ends;
  }

  void recordTelemetry() {
    const auto& n = sim_.state();
    const auto e = sim::eulerFromQuat(n.attitude);
    telemetry_->record({n.time_s, n.position_m, n.velocity_mps, e.roll_rad * kRadToDeg,
                        e.pitch_rad * kRadToDeg, e.yaw_rad * kRadToDeg, n.angular_velocity_radps,
                        n.imu.sample.specific_force_mps2, n.imu.sample.gyro_radps, sticks_, aux1_,
                        out_.motors, out_.armed, out_.mode, fc_roll_deg_, fc_pitch_deg_,
                        fc_altitude_m_, task_.target()});
  }

  void end(SessionEnd how, std::string reason) {
    result_.end = how;
    result_.reason = std::move(reason);
  }

  void finish() {
    if (result_.end == SessionEnd::Completed && !result_.was_armed) {
      char why[96];
      std::snprintf(why, sizeof why, "the FC never armed (AUX1 allowed from %.1f s on)",
                    spec_.arm_at_s);
      end(SessionEnd::NotArmed, why);
      if (!fc_.armingBlockers().empty()) result_.reason += "; blocked by " + fc_.armingBlockers();
    }
    const auto& fin = sim_.state();
    events_.fill(result_.events);
    result_.events.ground_touchdowns = fin.events.ground_touchdowns;
    result_.events.boundary_exits = fin.events.boundary_exits;
    result_.events.max_impact_speed_mps = fin.events.max_impact_speed_mps;
    result_.estimates = estimates_.result();
    result_.wall_s = std::chrono::duration<double>(clock::now() - wall_start_).count();
    if (!fc_.lockstep()) timing_.fill(result_);
  }

  static constexpr double kSettleS = 5.0;

  sim::Simulator& sim_;
  FcBackend& fc_;
  Pilot& pilot_;
  Task& task_;
  const SessionSpec& spec_;
  TelemetrySink* const telemetry_;
  const bool fc_loops_;
  const std::atomic<bool>* const stop_;
  const double dt_;
  const int fc_every_, pilot_every_, telemetry_every_;
  const bool average_imu_;

  SessionResult result_;
  FcOutput out_{};
  Sticks sticks_{};
  bool aux1_ = false;
  std::array<std::uint16_t, 8> rc_sent_ = kSafeRcFrameUs;
  // never before arming
  double settle_s_ = std::numeric_limits<double>::infinity();
  FlightEventTracker events_;
  EstimateComparer estimates_;
  ExchangeTiming timing_;
  sim::ImuAverage imu_average_;
  double fc_roll_deg_ = std::nan(""), fc_pitch_deg_ = std::nan(""), fc_altitude_m_ = std::nan("");
  clock::time_point wall_start_, last_exchange_;
};

}  // namespace

SessionResult runSession(sim::Simulator& sim, FcBackend& fc, Pilot& pilot, Task& task,
                         const SessionSpec& spec, TelemetrySink* telemetry,
                         const std::atomic<bool>* stop) {
  return SessionLoop(sim, fc, pilot, task, spec, telemetry, stop).run();
}

}  // namespace hil
