// NEAT parameters. Defaults are the NEAT paper's (Stanley & Miikkulainen 2002, section 4.1) with
// the quadcopter paper's population of 40; configs/neat.md-style help lives in the settings table.
#pragma once

#include <cstdint>

#include "neatpilot/neat/activation.hpp"

namespace neat {

struct NeatParams {
  int population_size = 40;
  int inputs = 6;  // not counting the bias
  int outputs = 4;
  Activation activation = Activation::SteepenedSigmoid;
  bool per_node_activation = false;     // let mutation change a hidden node's function
  double mutate_activation_prob = 0.0;  // per genome, when per_node_activation is on
  bool recurrent = false;               // add-connection may close cycles (one-step delay)

  // compatibility distance: c1 * E / N + c2 * D / N + c3 * W
  double excess_coefficient = 1.0;
  double disjoint_coefficient = 1.0;
  double weight_coefficient = 0.4;
  double compatibility_threshold = 3.0;  // starting value of the dynamic threshold
  int target_species = 0;                // 0: fixed threshold; otherwise steer towards it
  double threshold_step = 0.3;
  double threshold_min = 0.3;
  int normalise_below_genes = 20;  // N = 1 when both genomes are smaller than this

  int stagnation_generations = 15;
  int protected_species = 2;  // the best species never go extinct by stagnation
  // when the population's best has not improved for this many generations, only the two best
  // species reproduce, half the population each (the NEAT paper's rule; 0: off)
  int population_stagnation_generations = 20;
  int elitism_min_species_size = 6;  // "more than five networks": copy the champion
  double survival_threshold = 0.2;   // fraction of each species allowed to breed

  double mutate_only_prob = 0.25;  // offspring from mutation alone
  double mate_only_prob = 0.2;     // crossover offspring left unmutated
  double interspecies_mate_prob = 0.001;
  double disable_inherit_prob = 0.75;
  // parents of equal fitness: true, the smaller counts as the fitter and alone passes on its
  // disjoint and excess genes (NEAT's reference implementation); false, the first parent's all
  // and each of the other's at even odds, which grows genomes when many fitnesses tie
  bool ties_prefer_smaller = true;

  double weight_mutate_prob = 0.8;      // per genome
  double weight_connection_prob = 1.0;  // per weight: mutated at all (the paper: every weight)
  double weight_perturb_prob = 0.9;     // per mutated weight, else replaced
  double weight_perturb_power = 2.5;    // uniform perturbation in +-power
  double weight_init_range = 1.0;       // initial and replacement weights in +-range
  double weight_max = 8.0;              // |w| clamp
  double add_node_prob = 0.03;
  double add_connection_prob = 0.05;
  double toggle_enable_prob = 0.0;
  double delete_connection_prob = 0.0;
  int add_connection_tries = 20;
};

/// Throws std::invalid_argument naming the first parameter out of range.
void validate(const NeatParams& p);

}  // namespace neat
