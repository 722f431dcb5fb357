#include "neatpilot/host/episode/episode.hpp"

#include "neatpilot/host/config/sim_config.hpp"

namespace host {
namespace {

struct StopOnExit {
  hil::FcBackend& backend;
  ~StopOnExit() { backend.stop(); }
};

}  // namespace

EpisodeConditions episodeConditionsFrom(const Config& c) {
  EpisodeConditions e;
  e.model = airframeModelFrom(c);
  e.environment = environmentFrom(c);
  e.randomization = randomizationFrom(c);
  e.session = sessionSpecFrom(c);
  e.start_z_m = c.getDouble("scenario.start_z_m");
  e.task = taskSpecFrom(c);
  if (std::holds_alternative<TakeoffLandTaskSpec>(e.task) && e.start_z_m > 0) {
    throw ConfigError(
        "task.kind = takeoff_land starts on the ground: scenario.start_z_m must be 0");
  }
  return e;
}

sim::InitialPose startPose(const sim::AirframeModel& model, double start_z_m) {
  if (start_z_m > 0) return sim::hoverPose(model, {0, 0, start_z_m});
  sim::InitialPose ground;
  ground.position_m = {0, 0, model.spec.collision_box_m.z() / 2};
  return ground;
}

EpisodeFlier::EpisodeFlier(const EpisodeConditions& conditions, FcConnection& fc)
    : c_(conditions),
      fc_(fc),
      varied_model_(conditions.model),
      varied_env_(conditions.environment),
      session_(conditions.session),
      task_(makeTask(conditions.task, session_)) {
  if (!c_.randomization.enabled) {
    sim_ = std::make_unique<sim::Simulator>(c_.model, c_.environment);
  }
}

EpisodeFlier::~EpisodeFlier() = default;

void EpisodeFlier::setOnboardPilot(hil::OnboardPilot* pilot, int every_loops) {
  onboard_ = pilot;
  onboard_every_ = every_loops;
}

const sim::AirframeModel& EpisodeFlier::lastModel() const {
  return c_.randomization.enabled ? varied_model_ : c_.model;
}

EpisodeOutcome EpisodeFlier::fly(hil::Pilot& pilot, std::uint64_t seed,
                                 hil::TelemetrySink* telemetry, const std::atomic<bool>* stop,
                                 const char* real_motors_refusal, double duration_s) {
  if (c_.randomization.enabled) {
    // the episode's own airframe, IMU biases and wind; ODE's body takes its mass when built
    sim_.reset();
    auto v = sim::randomizeEpisode(c_.model, c_.environment.imu, c_.environment.wind,
                                   c_.randomization, seed);
    varied_model_ = std::move(v.model);
    varied_env_.imu = v.imu;
    varied_env_.wind = v.wind;
    sim_ = std::make_unique<sim::Simulator>(varied_model_, varied_env_);
  }
  sim_->reset(startPose(sim_->model(), c_.start_z_m), seed);
  if (fc_.loopback) fc_.loopback->fc().setOnboardPilot(onboard_, onboard_every_);
  auto& backend = *fc_.backend;
  StopOnExit guard{backend};
  backend.start();
  if (real_motors_refusal && backend.mayDriveRealMotors()) {
    throw hil::FcNotReady(backend.describe() +
                          " is a real flight controller: " + real_motors_refusal);
  }
  EpisodeOutcome o;
  task_->prepare(seed);
  session_.duration_s = duration_s > 0 ? duration_s : c_.session.duration_s;
  o.session = hil::runSession(*sim_, backend, pilot, *task_, session_, telemetry, stop);
  backend.stop();
  o.fitness = task_->score(o.session);
  return o;
}

}  // namespace host
