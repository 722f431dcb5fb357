#include <stdexcept>
#include <string>

#include "neatpilot/neat/params.hpp"

namespace neat {
namespace {

void require(bool ok, const char* name, const char* rule) {
  if (!ok) throw std::invalid_argument(std::string("neat.") + name + " must be " + rule);
}

void probability(double v, const char* name) {
  require(v >= 0 && v <= 1, name, "in [0, 1]");
}

}  // namespace

void validate(const NeatParams& p) {
  require(p.population_size >= 2, "population_size", "at least 2");
  require(p.inputs >= 1, "inputs", "at least 1");
  require(p.outputs >= 1, "outputs", "at least 1");
  require(p.compatibility_threshold > 0, "compatibility_threshold", "positive");
  require(p.target_species >= 0, "target_species", "0 or more");
  require(p.threshold_min > 0, "threshold_min", "positive");
  require(p.stagnation_generations >= 1, "stagnation_generations", "at least 1");
  require(p.population_stagnation_generations >= 0, "population_stagnation_generations",
          "0 (off) or more");
  require(p.survival_threshold > 0 && p.survival_threshold <= 1, "survival_threshold", "in (0, 1]");
  require(p.weight_max > 0, "weight_max", "positive");
  require(p.weight_init_range > 0 && p.weight_init_range <= p.weight_max, "weight_init_range",
          "positive and at most weight_max");
  probability(p.mutate_only_prob, "mutate_only_prob");
  probability(p.mate_only_prob, "mate_only_prob");
  probability(p.interspecies_mate_prob, "interspecies_mate_prob");
  probability(p.disable_inherit_prob, "disable_inherit_prob");
  probability(p.weight_mutate_prob, "weight_mutate_prob");
  probability(p.weight_perturb_prob, "weight_perturb_prob");
  probability(p.weight_connection_prob, "weight_connection_prob");
  probability(p.add_node_prob, "add_node_prob");
  probability(p.add_connection_prob, "add_connection_prob");
  probability(p.toggle_enable_prob, "toggle_enable_prob");
  probability(p.delete_connection_prob, "delete_connection_prob");
  probability(p.mutate_activation_prob, "mutate_activation_prob");
}

}  // namespace neat
