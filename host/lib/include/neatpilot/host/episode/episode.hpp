// One episode, flown the same way by every caller (train, evaluate, fly, export, bench): the
// episode's airframe, surroundings and task drawn from its seed, a fresh simulator state, the
// backend started (the loopback reboots its virtual FC) and stopped on every path, the session
// flown and scored by the task.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

#include "neatpilot/hil/pilots/pilot.hpp"
#include "neatpilot/hil/session/session.hpp"
#include "neatpilot/host/config/config.hpp"
#include "neatpilot/host/fc/fc_connection.hpp"
#include "neatpilot/host/tasks/task_spec.hpp"
#include "neatpilot/sim/airframe/randomization.hpp"
#include "neatpilot/sim/simulator.hpp"

namespace host {

/// What every episode of a run or an evaluation shares: read-only, shared across threads.
struct EpisodeConditions {
  sim::AirframeModel model;  // nominal; an episode may vary it (randomization)
  sim::EnvironmentSpec environment;
  sim::RandomizationSpec randomization;
  hil::SessionSpec session;
  double start_z_m = 0;  // 0: on the ground; else hovering there, rotors at hover speed
  TaskSpec task;
};

EpisodeConditions episodeConditionsFrom(const Config& c);

struct EpisodeOutcome {
  hil::SessionResult session;
  FitnessBreakdown fitness;  // the task's score
};

/// Where the episode's quad starts, for its own (possibly varied) airframe.
sim::InitialPose startPose(const sim::AirframeModel& model, double start_z_m);

/// One worker's flight kit: an FC connection and a simulator reused episode after episode.
class EpisodeFlier {
 public:
  EpisodeFlier(const EpisodeConditions& conditions, FcConnection& fc);
  ~EpisodeFlier();
  EpisodeFlier(const EpisodeFlier&) = delete;
  EpisodeFlier& operator=(const EpisodeFlier&) = delete;

  /// A network flown on board the virtual FC from now on (loopback only; nullptr removes it).
  void setOnboardPilot(hil::OnboardPilot* pilot, int every_loops);
  /// With `real_motors_refusal` set, a backend that may spin real motors is refused with it.
  /// Throws what start() throws (FcNotReady, TransportError); a session's own ending (a lost
  /// link, an FC that never arms) is in the outcome, not thrown.
  /// `duration_s` > 0 flies that long instead of the conditions' episode length (a training
  /// curriculum's short episodes); the task scores the flight at that length.
  EpisodeOutcome fly(hil::Pilot& pilot, std::uint64_t seed, hil::TelemetrySink* telemetry,
                     const std::atomic<bool>* stop, const char* real_motors_refusal,
                     double duration_s = 0);
  hil::FcBackend& backend() { return *fc_.backend; }
  /// This flier's task, as the last episode left it (its course, its stage).
  const EpisodeTask& task() const { return *task_; }
  /// The airframe the last episode flew (the nominal one without randomization).
  const sim::AirframeModel& lastModel() const;

 private:
  const EpisodeConditions& c_;
  FcConnection& fc_;
  sim::AirframeModel varied_model_;
  sim::EnvironmentSpec varied_env_;
  std::unique_ptr<sim::Simulator> sim_;
  hil::SessionSpec session_;           // the conditions' own, but for the episode's length
  std::unique_ptr<EpisodeTask> task_;  // reads session_
  hil::OnboardPilot* onboard_ = nullptr;
  int onboard_every_ = 1;
};

}  // namespace host
