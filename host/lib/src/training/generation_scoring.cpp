#include "neatpilot/host/training/generation_scoring.hpp"

#include <algorithm>

namespace host {
namespace {

bool allFlown(const std::vector<EpisodeScore>& scores) {
  return std::all_of(scores.begin(), scores.end(), [](const EpisodeScore& s) { return s.flown; });
}

}  // namespace

std::vector<std::size_t> bestGenomes(std::span<const neat::Genome> genomes, int count) {
  std::vector<std::size_t> order(genomes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return genomes[a].fitness > genomes[b].fitness;
  });
  order.resize(std::min(order.size(), static_cast<std::size_t>(std::max(count, 0))));
  return order;
}

ValidationScore scoreEpisodes(std::span<const EpisodeScore> episodes, const AggregateSpec& a) {
  ValidationScore score;
  score.episodes = static_cast<int>(episodes.size());
  std::vector<double> fitness;
  fitness.reserve(episodes.size());
  for (const auto& e : episodes) {
    fitness.push_back(e.fitness);
    score.succeeded += e.succeeded;
    score.completed += e.completed;
  }
  score.fitness = aggregateFitness(fitness, a);
  return score;
}

GenerationScores scoreGeneration(EpisodeFarm& farm, const TrainingSetup& setup,
                                 std::span<const neat::Genome> genomes, int generation,
                                 const std::atomic<bool>* stop) {
  // common random numbers: the same K episodes for every genome of this generation
  const auto k = static_cast<std::size_t>(setup.episodes.trials);
  std::vector<EpisodeJob> jobs;
  jobs.reserve(genomes.size() * k);
  for (std::size_t g = 0; g < genomes.size(); ++g) {
    for (std::size_t t = 0; t < k; ++t) {
      jobs.push_back({static_cast<std::uint32_t>(g),
                      trainingEpisodeSeed(setup.seed, generation, static_cast<int>(t))});
    }
  }
  const auto scores = farm.fly(genomes, jobs, stop);
  GenerationScores r;
  if (!allFlown(scores)) {
    r.interrupted = true;
    return r;
  }
  r.episodes = static_cast<std::int64_t>(jobs.size());
  r.fitness.resize(genomes.size());
  std::vector<double> fitness(k);
  for (std::size_t g = 0; g < genomes.size(); ++g) {
    bool all_completed = true, all_succeeded = true;
    for (std::size_t t = 0; t < k; ++t) {
      const auto& e = scores[g * k + t];
      fitness[t] = e.fitness;
      all_completed = all_completed && e.completed;
      all_succeeded = all_succeeded && e.succeeded;
      r.tally.crashes += e.crashed;
      r.tally.boundary_exits += e.left_box;
      r.tally.deflection_events += static_cast<int>(e.deflection_events);
      r.tally.alignment_events += static_cast<int>(e.alignment_events);
    }
    r.fitness[g] = aggregateFitness(fitness, setup.aggregate);
    r.tally.completed += all_completed;
    r.tally.succeeded += all_succeeded;
  }
  return r;
}

ValidationResult validateBest(EpisodeFarm& farm, const TrainingSetup& setup,
                              std::span<const neat::Genome> genomes,
                              const std::vector<std::uint64_t>& seeds,
                              const std::atomic<bool>* stop) {
  ValidationResult r;
  if (seeds.empty()) return r;
  const auto top = bestGenomes(genomes, setup.episodes.validation_top);
  std::vector<EpisodeJob> jobs;
  for (const auto g : top) {
    for (const auto seed : seeds) jobs.push_back({static_cast<std::uint32_t>(g), seed});
  }
  const auto scores = farm.fly(genomes, jobs, stop);
  if (!allFlown(scores)) {
    r.interrupted = true;
    return r;
  }
  r.episodes = static_cast<std::int64_t>(jobs.size());
  const std::size_t v = seeds.size();
  for (std::size_t i = 0; i < top.size(); ++i) {
    const auto score = scoreEpisodes(std::span(scores).subspan(i * v, v), setup.aggregate);
    if (!r.best || score.better(r.score)) {
      r.best = top[i];
      r.score = score;
    }
  }
  return r;
}

}  // namespace host
