#include "neatpilot/host/training_setup.hpp"

#include <algorithm>
#include <stdexcept>

#include "neatpilot/host/sim_config.hpp"
#include "neatpilot/sim/rng.hpp"

namespace host {

neat::NeatParams neatParamsFrom(const Config& c, int inputs) {
  neat::NeatParams p;
  p.population_size = c.getInt("neat.population_size");
  p.inputs = inputs;
  p.outputs = kPilotOutputs;
  const auto f = neat::activationFromName(c.getString("neat.activation"));
  if (!f) {
    throw ConfigError("neat.activation: '" + c.getString("neat.activation") +
                      "' is not one of steepened_sigmoid, sigmoid, gaussian, tanh, relu, identity");
  }
  p.activation = *f;
  p.per_node_activation = c.getBool("neat.per_node_activation");
  p.mutate_activation_prob = c.getDouble("neat.mutate_activation_prob");
  p.recurrent = c.getBool("neat.recurrent");
  p.excess_coefficient = c.getDouble("neat.excess_coefficient");
  p.disjoint_coefficient = c.getDouble("neat.disjoint_coefficient");
  p.weight_coefficient = c.getDouble("neat.weight_coefficient");
  p.compatibility_threshold = c.getDouble("neat.compatibility_threshold");
  p.target_species = c.getInt("neat.target_species");
  p.threshold_step = c.getDouble("neat.threshold_step");
  p.threshold_min = c.getDouble("neat.threshold_min");
  p.normalise_below_genes = c.getInt("neat.normalise_below_genes");
  p.stagnation_generations = c.getInt("neat.stagnation_generations");
  p.protected_species = c.getInt("neat.protected_species");
  p.ties_prefer_smaller = c.getBool("neat.ties_prefer_smaller");
  p.population_stagnation_generations = c.getInt("neat.population_stagnation_generations");
  p.elitism_min_species_size = c.getInt("neat.elitism_min_species_size");
  p.survival_threshold = c.getDouble("neat.survival_threshold");
  p.mutate_only_prob = c.getDouble("neat.mutate_only_prob");
  p.mate_only_prob = c.getDouble("neat.mate_only_prob");
  p.interspecies_mate_prob = c.getDouble("neat.interspecies_mate_prob");
  p.disable_inherit_prob = c.getDouble("neat.disable_inherit_prob");
  p.weight_mutate_prob = c.getDouble("neat.weight_mutate_prob");
  p.weight_perturb_prob = c.getDouble("neat.weight_perturb_prob");
  p.weight_connection_prob = c.getDouble("neat.weight_connection_prob");
  p.weight_perturb_power = c.getDouble("neat.weight_perturb_power");
  p.weight_init_range = c.getDouble("neat.weight_init_range");
  p.weight_max = c.getDouble("neat.weight_max");
  p.add_node_prob = c.getDouble("neat.add_node_prob");
  p.add_connection_prob = c.getDouble("neat.add_connection_prob");
  p.toggle_enable_prob = c.getDouble("neat.toggle_enable_prob");
  p.delete_connection_prob = c.getDouble("neat.delete_connection_prob");
  try {
    neat::validate(p);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  return p;
}

TrainingSetup trainingSetupFrom(const Config& c, const std::string& fc) {
  TrainingSetup s;
  s.config = c;
  s.conditions = episodeConditionsFrom(c);
  s.conditions.session.end_on_crash = c.getBool("train.end_on_crash");
  s.io = pilotIoFrom(c);
  s.neat = neatParamsFrom(c, s.io.inputCount());
  s.fc = parseFcAddress(fc);
  s.trials = c.getInt("train.trials");
  const std::string aggregate = c.getString("train.aggregate");
  if (aggregate == "mean") {
    s.aggregate.kind = Aggregate::Mean;
  } else if (aggregate == "min") {
    s.aggregate.kind = Aggregate::Min;
  } else if (aggregate == "quantile") {
    s.aggregate.kind = Aggregate::Quantile;
  } else {
    throw ConfigError("train.aggregate: '" + aggregate + "' is not one of mean, min, quantile");
  }
  s.aggregate.quantile = c.getDouble("train.aggregate_quantile");
  s.validation_episodes = c.getInt("train.validation_episodes");
  s.validation_top = c.getInt("train.validation_top");
  if (s.validation_episodes > 0 && s.validation_top < 1) {
    throw ConfigError("train.validation_top must be at least 1 when train.validation_episodes > 0");
  }
  s.seed = static_cast<std::uint64_t>(c.getInt("train.seed"));
  (void)fcConfigFrom(c);  // reject a bad [fc] tune before any episode
  return s;
}

double aggregateFitness(std::span<const double> episodes, const AggregateSpec& a) {
  if (episodes.empty()) return 0;
  if (a.kind == Aggregate::Mean) {
    double sum = 0;
    for (const double v : episodes) sum += v;
    return sum / static_cast<double>(episodes.size());
  }
  std::vector<double> sorted(episodes.begin(), episodes.end());
  std::sort(sorted.begin(), sorted.end());
  if (a.kind == Aggregate::Min) return sorted.front();
  const double pos = std::clamp(a.quantile, 0.0, 1.0) * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(pos);
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

namespace {
// the first word of a seed path says which set of episodes it belongs to
constexpr std::uint64_t kTrainingEpisodes = 1, kValidationEpisodes = 2;
}  // namespace

std::uint64_t trainingEpisodeSeed(std::uint64_t run_seed, int generation, int trial) {
  return sim::deriveSeed(run_seed, {kTrainingEpisodes, static_cast<std::uint64_t>(generation),
                                    static_cast<std::uint64_t>(trial)});
}

std::uint64_t validationEpisodeSeed(std::uint64_t run_seed, int index) {
  return sim::deriveSeed(run_seed, {kValidationEpisodes, static_cast<std::uint64_t>(index)});
}

std::vector<std::uint64_t> validationEpisodeSeeds(const TrainingSetup& s) {
  std::vector<std::uint64_t> seeds;
  for (int v = 0; v < s.validation_episodes; ++v) seeds.push_back(validationEpisodeSeed(s.seed, v));
  return seeds;
}

}  // namespace host
