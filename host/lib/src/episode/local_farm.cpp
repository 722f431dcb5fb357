#include "neatpilot/host/episode/local_farm.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace host {

struct LocalFarm::Worker {
  Worker(const TrainingSetup& setup, const FcAddress& address)
      : fc(openFc(address, setup.fc, false)), flier(setup.conditions, *fc) {}
  std::unique_ptr<FcConnection> fc;
  EpisodeFlier flier;
};

const hil::FcBackend& LocalFarm::backend(std::size_t worker) const {
  return *workers_.at(worker)->fc->backend;
}

std::vector<std::unique_ptr<LocalFarm::Worker>> LocalFarm::openWorkers(const TrainingSetup& setup,
                                                                       int workers) {
  const auto n = static_cast<std::size_t>(std::max(1, workers));
  if (fliesOnBench(setup) && n != setup.fcs.size()) {
    throw std::invalid_argument("a bench of " + std::to_string(setup.fcs.size()) +
                                " FCs has one worker each, not " + std::to_string(n));
  }
  std::vector<std::unique_ptr<LocalFarm::Worker>> out;
  for (std::size_t w = 0; w < n; ++w) {
    out.push_back(
        std::make_unique<LocalFarm::Worker>(setup, setup.fcs[fliesOnBench(setup) ? w : 0]));
  }
  return out;
}

LocalFarm::LocalFarm(const TrainingSetup& setup, int workers)
    : setup_(setup), workers_(openWorkers(setup, workers)), threads_(workers_.size()) {}

LocalFarm::~LocalFarm() = default;

std::vector<EpisodeScore> LocalFarm::fly(std::span<const neat::Genome> genomes,
                                         std::span<const EpisodeJob> jobs,
                                         const std::atomic<bool>* stop) {
  std::vector<EpisodeScore> out(jobs.size());
  run(jobs.size(), [&](std::size_t w, std::size_t i) {
    out[i] = flyJob(w, genomes[jobs[i].genome], jobs[i].seed, stop, jobs[i].duration_s);
    out[i].worker = static_cast<std::uint16_t>(w);
  });
  return out;
}

EpisodeScore LocalFarm::flyJob(std::size_t worker, const neat::Genome& genome, std::uint64_t seed,
                               const std::atomic<bool>* stop, double duration_s) {
  EpisodeScore r;
  if (stop && stop->load()) return r;
  const auto o = flyGenome(worker, genome, seed, nullptr, stop, duration_s);
  if (o.session.end == hil::SessionEnd::Interrupted) return r;
  r.flown = true;
  r.fitness = o.fitness.total;
  r.completed = o.fitness.completed;
  r.succeeded = o.fitness.succeeded;
  r.crashed = o.fitness.crashed;
  r.left_box = o.fitness.left_box;
  r.deflection_events = o.session.events.deflection_events;
  r.alignment_events = o.session.events.alignment_events;
  return r;
}

EpisodeOutcome LocalFarm::flyGenome(std::size_t worker, const neat::Genome& genome,
                                    std::uint64_t seed, hil::TelemetrySink* telemetry,
                                    const std::atomic<bool>* stop, double duration_s) {
  auto& flier = workers_[worker]->flier;
  GenomePilot pilot(genome, setup_.io);
  auto o = flier.fly(pilot, seed, telemetry, stop,
                     "training flies on loopback, SITL or the virtual FC, never on a board "
                     "that can spin motors",
                     duration_s);
  const auto& backend = flier.backend();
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
