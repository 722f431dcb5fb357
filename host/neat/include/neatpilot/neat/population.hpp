// A population and its species across generations: speciation against last generation's
// representatives, a dynamic threshold, explicit fitness sharing, stagnation, elitism and
// reproduction. The caller evaluates genomes() (any real fitness; a generation with negative
// values is shifted up by its lowest for sharing), then calls speciate() and reproduce().
// Everything that decides the next generation lives in this object, so saving it
// (population_json.hpp) and loading it continues a run bit for bit.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "neatpilot/neat/genome.hpp"
#include "neatpilot/neat/innovation.hpp"
#include "neatpilot/neat/params.hpp"
#include "neatpilot/neat/rng.hpp"

namespace neat {

struct Species {
  std::int64_t id = 0;
  Genome representative;
  double best_fitness = 0;  // best ever (raw fitness)
  int last_improved = 0;    // generation
  int created = 0;
  std::vector<std::size_t> members;  // indices into the current generation (not saved)
};

struct GenerationStats {
  int generation = 0;
  double best_fitness = 0, mean_fitness = 0, median_fitness = 0;
  std::size_t best_index = 0;
  int species = 0;
  double mean_complexity = 0;
  int best_complexity = 0;
  double compatibility_threshold = 0;
};

class Population {
 public:
  /// A first generation of initial genomes drawn from `seed`.
  Population(const NeatParams& params, std::uint64_t seed);

  /// Restores a saved population (see population_json.hpp).
  struct Saved {
    int generation = 0;
    std::vector<Genome> genomes;
    std::vector<Species> species;
    double threshold = 0;
    std::int64_t next_innovation = 0;
    std::int32_t next_node = 0;
    std::int64_t next_genome_id = 0;
    std::int64_t next_species_id = 0;
    std::uint64_t rng_state = 0, rng_increment = 1;
    double best_fitness = -std::numeric_limits<double>::infinity();  // best ever, any genome
    int best_improved = 0;                                           // generation
  };
  Population(const NeatParams& params, Saved saved);
  Saved save() const;

  int generation() const { return generation_; }
  std::vector<Genome>& genomes() { return genomes_; }
  const std::vector<Genome>& genomes() const { return genomes_; }
  const NeatParams& params() const { return params_; }
  double threshold() const { return threshold_; }

  /// Speciates the evaluated generation and returns its statistics (species count included).
  GenerationStats speciate();
  /// Breeds the next generation from the speciated one; call after speciate().
  void reproduce();
  const std::vector<Species>& species() const { return species_; }

 private:
  int offspringFor(std::vector<int>& counts);
  Genome breed(const std::vector<std::size_t>& pool);

  NeatParams params_;
  int generation_ = 0;
  std::vector<Genome> genomes_;
  std::vector<Species> species_;
  double threshold_;
  InnovationTracker tracker_;
  std::int64_t next_genome_id_ = 0;
  std::int64_t next_species_id_ = 0;
  Rng rng_;
  // the population-wide stagnation rule's memory
  double best_fitness_ = -std::numeric_limits<double>::infinity();
  int best_improved_ = 0;
};

}  // namespace neat
