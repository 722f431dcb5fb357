#include "neatpilot/host/episode/episode_runner.hpp"

namespace host {

EpisodeRunner::EpisodeRunner(const TrainingSetup& setup, const FcAddress& fc)
    : setup_(setup),
      fc_(openFc(fc, setup.config, false)),
      flier_(std::make_unique<EpisodeFlier>(setup.conditions, *fc_)) {}

EpisodeRunner::~EpisodeRunner() = default;

EpisodeOutcome EpisodeRunner::fly(const neat::Genome& genome, std::uint64_t seed,
                                  hil::TelemetrySink* telemetry, const std::atomic<bool>* stop) {
  GenomePilot pilot(genome, setup_.io);
  auto o = flier_->fly(pilot, seed, telemetry, stop,
                       "training flies on loopback, SITL or the virtual FC, never on a board "
                       "that can spin motors");
  const auto& backend = flier_->backend();
  if (o.session.end == hil::SessionEnd::LinkLost) {
    throw msp::TransportError(msp::TransportErrorKind::Disconnected,
                              backend.describe() + ": " + o.session.reason);
  }
  if (o.session.end == hil::SessionEnd::NotArmed) {
    throw hil::FcNotReady(backend.describe() + ": " + o.session.reason);
  }
  return o;
}

}  // namespace host
