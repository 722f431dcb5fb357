#include "neatpilot/neat/population.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include "neatpilot/neat/operators.hpp"

namespace neat {
namespace {

// Sharing needs fitness >= 0. When a generation has negative fitness (penalties outweighing
// rewards), every genome is raised by the lowest value, so selection still sees the order.
double lowestFitness(const std::vector<Genome>& genomes) {
  double low = 0;
  for (const auto& g : genomes) low = std::min(low, g.fitness);
  return low;
}

}  // namespace

Population::Population(const NeatParams& params, std::uint64_t seed)
    : params_(params),
      threshold_(params.compatibility_threshold),
      tracker_(initialInnovationCount(params), initialNodeCount(params)),
      rng_(seed) {
  validate(params_);
  for (int i = 0; i < params_.population_size; ++i) {
    genomes_.push_back(initialGenome(params_, next_genome_id_++, rng_));
  }
}

Population::Population(const NeatParams& params, Saved saved)
    : params_(params),
      generation_(saved.generation),
      genomes_(std::move(saved.genomes)),
      species_(std::move(saved.species)),
      threshold_(saved.threshold),
      tracker_(saved.next_innovation, saved.next_node),
      next_genome_id_(saved.next_genome_id),
      next_species_id_(saved.next_species_id),
      rng_(Rng::restore(saved.rng_state, saved.rng_increment)),
      best_fitness_(saved.best_fitness),
      best_improved_(saved.best_improved) {
  validate(params_);
  for (const auto& g : genomes_) {
    if (g.inputs != params_.inputs || g.outputs != params_.outputs) {
      throw std::invalid_argument(
          "saved population has " + std::to_string(g.inputs) + " inputs and " +
          std::to_string(g.outputs) + " outputs; the configuration asks for " +
          std::to_string(params_.inputs) + " and " + std::to_string(params_.outputs));
    }
  }
}

Population::Saved Population::save() const {
  Saved s;
  s.generation = generation_;
  s.genomes = genomes_;
  s.species = species_;
  for (auto& sp : s.species) sp.members.clear();
  s.threshold = threshold_;
  s.next_innovation = tracker_.nextInnovation();
  s.next_node = tracker_.nextNode();
  s.next_genome_id = next_genome_id_;
  s.next_species_id = next_species_id_;
  s.rng_state = rng_.state();
  s.rng_increment = rng_.increment();
  s.best_fitness = best_fitness_;
  s.best_improved = best_improved_;
  return s;
}

GenerationStats Population::speciate() {
  for (auto& s : species_) s.members.clear();
  for (std::size_t i = 0; i < genomes_.size(); ++i) {
    Species* home = nullptr;
    for (auto& s : species_) {
      if (compatibilityDistance(genomes_[i], s.representative, params_) < threshold_) {
        home = &s;
        break;
      }
    }
    if (!home) {
      Species s;
      s.id = next_species_id_++;
      s.representative = genomes_[i];
      s.created = generation_;
      s.last_improved = generation_;
      s.best_fitness = genomes_[i].fitness;
      species_.push_back(std::move(s));
      home = &species_.back();
    }
    home->members.push_back(i);
  }
  std::erase_if(species_, [](const Species& s) { return s.members.empty(); });
  for (auto& s : species_) {
    std::stable_sort(s.members.begin(), s.members.end(), [&](std::size_t a, std::size_t b) {
      return genomes_[a].fitness > genomes_[b].fitness;
    });
    const double best = genomes_[s.members.front()].fitness;
    if (best > s.best_fitness) {
      s.best_fitness = best;
      s.last_improved = generation_;
    }
  }

  GenerationStats st;
  st.generation = generation_;
  st.species = static_cast<int>(species_.size());
  st.compatibility_threshold = threshold_;
  std::vector<double> f;
  double complexity = 0;
  for (std::size_t i = 0; i < genomes_.size(); ++i) {
    f.push_back(genomes_[i].fitness);
    complexity += genomes_[i].complexity();
    if (genomes_[i].fitness > genomes_[st.best_index].fitness) st.best_index = i;
  }
  st.best_fitness = genomes_[st.best_index].fitness;
  if (st.best_fitness > best_fitness_) {
    best_fitness_ = st.best_fitness;
    best_improved_ = generation_;
  }
  st.best_complexity = genomes_[st.best_index].complexity();
  st.mean_fitness = std::accumulate(f.begin(), f.end(), 0.0) / static_cast<double>(f.size());
  st.mean_complexity = complexity / static_cast<double>(f.size());
  std::sort(f.begin(), f.end());
  const std::size_t m = f.size() / 2;
  st.median_fitness = f.size() % 2 ? f[m] : 0.5 * (f[m - 1] + f[m]);
  return st;
}

int Population::offspringFor(std::vector<int>& counts) {
  // the best species (by best-ever fitness) are safe from stagnation, so the run never dies out
  std::vector<std::size_t> rank(species_.size());
  std::iota(rank.begin(), rank.end(), 0);
  std::stable_sort(rank.begin(), rank.end(), [&](std::size_t a, std::size_t b) {
    return species_[a].best_fitness > species_[b].best_fitness;
  });
  std::vector<char> alive(species_.size(), 1);
  for (std::size_t r = 0; r < rank.size(); ++r) {
    const auto& s = species_[rank[r]];
    const bool stagnant = generation_ - s.last_improved >= params_.stagnation_generations;
    if (stagnant && static_cast<int>(r) >= params_.protected_species) alive[rank[r]] = 0;
  }
  const int stalled = params_.population_stagnation_generations;
  if (stalled > 0 && generation_ - best_improved_ >= stalled) {
    // the whole population stalled: the two species with the best genomes of this generation
    // get half the offspring each, and the clock of all three restarts
    std::vector<std::size_t> now(species_.size());
    std::iota(now.begin(), now.end(), 0);
    std::stable_sort(now.begin(), now.end(), [&](std::size_t a, std::size_t b) {
      return genomes_[species_[a].members.front()].fitness >
             genomes_[species_[b].members.front()].fitness;
    });
    counts.assign(species_.size(), 0);
    const int pop = params_.population_size;
    if (now.size() == 1) {
      counts[now[0]] = pop;
    } else {
      counts[now[0]] = pop - pop / 2;
      counts[now[1]] = pop / 2;
      species_[now[1]].last_improved = generation_;
    }
    species_[now[0]].last_improved = generation_;
    best_improved_ = generation_;
    return pop;
  }
  // explicit fitness sharing: a species earns the sum of f / |S| over its members
  std::vector<double> share(species_.size(), 0.0);
  double total = 0;
  const double low = lowestFitness(genomes_);
  for (std::size_t k = 0; k < species_.size(); ++k) {
    if (!alive[k]) continue;
    const auto& s = species_[k];
    for (const auto i : s.members) {
      share[k] += (genomes_[i].fitness - low) / static_cast<double>(s.members.size());
    }
    total += share[k];
  }
  const int alive_count = static_cast<int>(std::count(alive.begin(), alive.end(), 1));
  const double pop = params_.population_size;
  std::vector<double> exact(species_.size(), 0.0);
  for (std::size_t k = 0; k < species_.size(); ++k) {
    if (!alive[k]) continue;
    exact[k] = total > 0 ? share[k] / total * pop : pop / alive_count;
  }
  // largest remainder, ties to the earlier species: the counts add up to the population exactly
  counts.assign(species_.size(), 0);
  int given = 0;
  for (std::size_t k = 0; k < species_.size(); ++k) {
    counts[k] = static_cast<int>(std::floor(exact[k]));
    given += counts[k];
  }
  std::vector<std::size_t> order(species_.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return exact[a] - std::floor(exact[a]) > exact[b] - std::floor(exact[b]);
  });
  for (std::size_t r = 0; given < params_.population_size; r = (r + 1) % order.size()) {
    if (!alive[order[r]]) continue;
    ++counts[order[r]];
    ++given;
  }
  return given;
}

Genome Population::breed(const std::vector<std::size_t>& pool) {
  const Genome& mum = genomes_[pool[rng_.below(static_cast<std::uint32_t>(pool.size()))]];
  Genome child;
  if (rng_.chance(params_.mutate_only_prob) || (pool.size() < 2 && species_.size() < 2)) {
    child = mum;
    child.id = next_genome_id_++;
    mutate(child, params_, tracker_, rng_);
    return child;
  }
  const Genome* dad = nullptr;
  if (species_.size() > 1 && rng_.chance(params_.interspecies_mate_prob)) {
    const auto& other = species_[rng_.below(static_cast<std::uint32_t>(species_.size()))];
    dad = &genomes_[other.members.front()];
  } else if (pool.size() > 1) {
    dad = &genomes_[pool[rng_.below(static_cast<std::uint32_t>(pool.size()))]];
  } else {
    dad = &mum;
  }
  child = crossover(mum, *dad, params_, next_genome_id_++, rng_);
  if (!rng_.chance(params_.mate_only_prob) || dad == &mum) {
    mutate(child, params_, tracker_, rng_);
  }
  child.evaluated = false;
  child.fitness = 0;
  return child;
}

void Population::reproduce() {
  std::vector<int> counts;
  offspringFor(counts);
  std::size_t champion = 0;
  for (std::size_t i = 0; i < genomes_.size(); ++i) {
    if (genomes_[i].fitness > genomes_[champion].fitness) champion = i;
  }

  std::vector<Genome> next;
  next.reserve(static_cast<std::size_t>(params_.population_size));
  tracker_.newGeneration();
  for (std::size_t k = 0; k < species_.size(); ++k) {
    const auto& s = species_[k];
    int left = counts[k];
    if (left == 0) continue;
    const bool holds_champion =
        std::find(s.members.begin(), s.members.end(), champion) != s.members.end();
    // elitism: the champion of a big species, and the population's champion, pass unchanged
    if (static_cast<int>(s.members.size()) >= params_.elitism_min_species_size || holds_champion) {
      Genome elite = genomes_[s.members.front()];
      elite.id = next_genome_id_++;
      elite.evaluated = false;
      next.push_back(std::move(elite));
      --left;
    }
    const auto breeders = std::max<std::size_t>(
        1, static_cast<std::size_t>(
               std::ceil(params_.survival_threshold * static_cast<double>(s.members.size()))));
    const std::vector<std::size_t> pool(s.members.begin(),
                                        s.members.begin() + static_cast<long>(breeders));
    for (; left > 0; --left) next.push_back(breed(pool));
  }
  // each species carries on represented by a random member of this generation
  for (auto& s : species_) {
    s.representative =
        genomes_[s.members[rng_.below(static_cast<std::uint32_t>(s.members.size()))]];
  }
  for (std::size_t k = 0; k < species_.size(); ++k) {
    if (counts[k] == 0) species_[k].members.clear();
  }
  std::erase_if(species_, [](const Species& s) { return s.members.empty(); });

  // the dynamic threshold steers the species count towards the target
  if (params_.target_species > 0) {
    const int n = static_cast<int>(species_.size());
    if (n < params_.target_species) threshold_ -= params_.threshold_step;
    if (n > params_.target_species) threshold_ += params_.threshold_step;
    threshold_ = std::max(threshold_, params_.threshold_min);
  }
  genomes_ = std::move(next);
  ++generation_;
}

}  // namespace neat
