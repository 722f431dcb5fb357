#include "neatpilot/host/training/generation_scoring.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

namespace {

// how many genomes fly the rest of the trials after the first: all without staging, else the
// share kept (at least the genomes validation takes, so that they are judged on every trial)
std::size_t promotedCount(const TrainingSetup& setup, std::size_t genomes) {
  const double keep = setup.episodes.staged_keep;
  if (keep >= 1.0 || setup.episodes.trials <= 1) return genomes;
  const auto kept = static_cast<std::size_t>(std::ceil(keep * static_cast<double>(genomes)));
  const int validated = setup.episodes.validation_episodes > 0 ? setup.episodes.validation_top : 1;
  const auto floor = static_cast<std::size_t>(std::max(1, validated));
  return std::min(genomes, std::max(kept, floor));
}

}  // namespace

GenerationScores scoreGeneration(EpisodeFarm& farm, const TrainingSetup& setup,
                                 std::span<const neat::Genome> genomes, int generation,
                                 const std::atomic<bool>* stop) {
  // common random numbers: the same K episodes for every genome of this generation
  const auto k = static_cast<std::size_t>(setup.episodes.trials);
  const auto n = genomes.size();
  const auto seed = [&](std::size_t t) {
    return trainingEpisodeSeed(setup.seed, generation, static_cast<int>(t));
  };
  const std::size_t promoted = promotedCount(setup, n);
  const auto& counts = setup.episodes;
  const double duration_s = counts.short_episode_s > 0 && generation < counts.short_generations
                                ? counts.short_episode_s
                                : 0.0;
  // staged: every genome flies the first trial, the best `promoted` of them the others
  std::vector<EpisodeJob> jobs;
  jobs.reserve(n * k);
  const std::size_t first_stage_trials = promoted < n ? 1 : k;
  for (std::size_t g = 0; g < n; ++g) {
    for (std::size_t t = 0; t < first_stage_trials; ++t) {
      jobs.push_back({static_cast<std::uint32_t>(g), seed(t), duration_s});
    }
  }
  auto scores = farm.fly(genomes, jobs, stop);
  GenerationScores r;
  if (!allFlown(scores)) {
    r.interrupted = true;
    return r;
  }
  // per genome, its flown episodes' scores in trial order
  std::vector<std::vector<EpisodeScore>> flown(n);
  for (std::size_t j = 0; j < jobs.size(); ++j) flown[jobs[j].genome].push_back(scores[j]);
  std::vector<bool> is_promoted(n, promoted == n);
  if (promoted < n) {
    std::vector<std::size_t> order(n);
    for (std::size_t g = 0; g < n; ++g) order[g] = g;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return flown[a][0].fitness > flown[b][0].fitness;
    });
    order.resize(promoted);
    std::sort(order.begin(), order.end());
    std::vector<EpisodeJob> rest;
    for (const auto g : order) {
      is_promoted[g] = true;
      for (std::size_t t = 1; t < k; ++t) {
        rest.push_back({static_cast<std::uint32_t>(g), seed(t), duration_s});
      }
    }
    const auto more = farm.fly(genomes, rest, stop);
    if (!allFlown(more)) {
      r.interrupted = true;
      return r;
    }
    for (std::size_t j = 0; j < rest.size(); ++j) flown[rest[j].genome].push_back(more[j]);
    r.episodes = static_cast<std::int64_t>(rest.size());
  }
  r.episodes += static_cast<std::int64_t>(jobs.size());
  r.fitness.resize(n);
  std::vector<double> fitness;
  double lowest_promoted = std::numeric_limits<double>::infinity();
  for (std::size_t g = 0; g < n; ++g) {
    bool all_completed = true, all_succeeded = true;
    fitness.clear();
    for (const auto& e : flown[g]) {
      fitness.push_back(e.fitness);
      all_completed = all_completed && e.completed;
      all_succeeded = all_succeeded && e.succeeded;
      r.tally.crashes += e.crashed;
      r.tally.boundary_exits += e.left_box;
      r.tally.deflection_events += static_cast<int>(e.deflection_events);
      r.tally.alignment_events += static_cast<int>(e.alignment_events);
    }
    r.fitness[g] = aggregateFitness(fitness, setup.aggregate);
    if (is_promoted[g]) lowest_promoted = std::min(lowest_promoted, r.fitness[g]);
    r.tally.completed += all_completed;
    r.tally.succeeded += all_succeeded;
  }
  // a genome judged on one episode never ranks above one judged on all of them: one lucky
  // episode must not outbid three
  for (std::size_t g = 0; g < n; ++g) {
    if (!is_promoted[g]) r.fitness[g] = std::min(r.fitness[g], lowest_promoted);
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
