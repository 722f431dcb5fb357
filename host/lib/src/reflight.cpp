#include "neatpilot/host/reflight.hpp"

#include <algorithm>

namespace host {

ReflightResult reflyBest(EpisodeFarm& bench, const TrainingSetup& setup,
                         std::span<const neat::Genome> genomes, int generation,
                         const std::atomic<bool>* stop) {
  ReflightResult r;
  std::vector<std::size_t> order(genomes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return genomes[a].fitness > genomes[b].fitness;
  });
  order.resize(std::min(order.size(), static_cast<std::size_t>(std::max(setup.reflight_top, 0))));
  const auto k = static_cast<std::size_t>(setup.trials);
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
  std::vector<double> fitness(k);
  for (std::size_t i = 0; i < order.size(); ++i) {
    ReflightRow row;
    row.generation = generation + 1;
    row.rank = static_cast<int>(i) + 1;
    row.genome_id = genomes[order[i]].id;
    row.loopback_fitness = genomes[order[i]].fitness;
    row.episodes = static_cast<int>(k);
    for (std::size_t t = 0; t < k; ++t) {
      const auto& e = scores[i * k + t];
      fitness[t] = e.fitness;
      row.bench_completed += e.completed;
      row.bench_hovered += e.hovered;
    }
    row.bench_fitness = aggregateFitness(fitness, setup.aggregate);
    r.rows.push_back(row);
  }
  return r;
}

}  // namespace host
