#include "neatpilot/host/training/reflight.hpp"

#include <algorithm>
#include <string>

#include "neatpilot/host/training/generation_scoring.hpp"

namespace host {

ReflightResult reflyBest(EpisodeFarm& bench, const TrainingSetup& setup,
                         std::span<const neat::Genome> genomes, int generation,
                         const std::atomic<bool>* stop) {
  ReflightResult r;
  const auto order = bestGenomes(genomes, setup.episodes.reflight_top);
  const auto k = static_cast<std::size_t>(setup.episodes.trials);
  std::vector<EpisodeJob> jobs;
  for (const auto g : order) {
    for (std::size_t t = 0; t < k; ++t) {
      jobs.push_back({static_cast<std::uint32_t>(g),
                      trainingEpisodeSeed(setup.seed, generation, static_cast<int>(t))});
    }
  }
  const auto scores = bench.fly(genomes, jobs, stop);
  if (!std::all_of(scores.begin(), scores.end(), [](const EpisodeScore& s) { return s.flown; })) {
    r.interrupted = true;
    return r;
  }
  r.episodes = static_cast<std::int64_t>(jobs.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    const auto there = scoreEpisodes(std::span(scores).subspan(i * k, k), setup.aggregate);
    ReflightRow row;
    row.generation = generation + 1;
    row.rank = static_cast<int>(i) + 1;
    row.genome_id = genomes[order[i]].id;
    row.loopback_fitness = genomes[order[i]].fitness;
    row.bench_fitness = there.fitness;
    row.episodes = there.episodes;
    row.bench_completed = there.completed;
    row.bench_succeeded = there.succeeded;
    for (std::size_t t = 0; t < k; ++t) {
      row.bench_fcs += (t ? " " : "") + std::to_string(scores[i * k + t].worker + 1);
    }
    r.rows.push_back(row);
  }
  return r;
}

}  // namespace host
