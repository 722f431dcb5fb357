#include "neatpilot/host/episode/episode_farm.hpp"

namespace host {

EpisodeScore flyEpisode(EpisodeRunner& runner, const neat::Genome& genome, std::uint64_t seed,
                        const std::atomic<bool>* stop) {
  EpisodeScore r;
  if (stop && stop->load()) return r;
  const auto o = runner.fly(genome, seed, nullptr, stop);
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

std::vector<EpisodeScore> flyOnPool(EvaluatorPool& pool, std::span<const neat::Genome> genomes,
                                    std::span<const EpisodeJob> jobs,
                                    const std::atomic<bool>* stop) {
  std::vector<EpisodeScore> out(jobs.size());
  pool.run(jobs.size(), [&](std::size_t w, std::size_t i) {
    out[i] = flyEpisode(pool.runner(w), genomes[jobs[i].genome], jobs[i].seed, stop);
    out[i].worker = static_cast<std::uint16_t>(w);
  });
  return out;
}

}  // namespace host
