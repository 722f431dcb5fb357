#include "neatpilot/host/training/training_setup.hpp"

#include <algorithm>
#include <stdexcept>

#include "neatpilot/host/config/settings_binding.hpp"
#include "neatpilot/host/config/sim_config.hpp"
#include "neatpilot/sim/rng.hpp"

namespace host {
namespace {

constexpr FieldBinding<neat::NeatParams> kNeatFields[] = {
    {"neat.population_size", &neat::NeatParams::population_size},
    {"neat.per_node_activation", &neat::NeatParams::per_node_activation},
    {"neat.mutate_activation_prob", &neat::NeatParams::mutate_activation_prob},
    {"neat.recurrent", &neat::NeatParams::recurrent},
    {"neat.excess_coefficient", &neat::NeatParams::excess_coefficient},
    {"neat.disjoint_coefficient", &neat::NeatParams::disjoint_coefficient},
    {"neat.weight_coefficient", &neat::NeatParams::weight_coefficient},
    {"neat.compatibility_threshold", &neat::NeatParams::compatibility_threshold},
    {"neat.target_species", &neat::NeatParams::target_species},
    {"neat.threshold_step", &neat::NeatParams::threshold_step},
    {"neat.threshold_min", &neat::NeatParams::threshold_min},
    {"neat.normalise_below_genes", &neat::NeatParams::normalise_below_genes},
    {"neat.stagnation_generations", &neat::NeatParams::stagnation_generations},
    {"neat.protected_species", &neat::NeatParams::protected_species},
    {"neat.ties_prefer_smaller", &neat::NeatParams::ties_prefer_smaller},
    {"neat.population_stagnation_generations",
     &neat::NeatParams::population_stagnation_generations},
    {"neat.elitism_min_species_size", &neat::NeatParams::elitism_min_species_size},
    {"neat.survival_threshold", &neat::NeatParams::survival_threshold},
    {"neat.mutate_only_prob", &neat::NeatParams::mutate_only_prob},
    {"neat.mate_only_prob", &neat::NeatParams::mate_only_prob},
    {"neat.interspecies_mate_prob", &neat::NeatParams::interspecies_mate_prob},
    {"neat.disable_inherit_prob", &neat::NeatParams::disable_inherit_prob},
    {"neat.weight_mutate_prob", &neat::NeatParams::weight_mutate_prob},
    {"neat.weight_perturb_prob", &neat::NeatParams::weight_perturb_prob},
    {"neat.weight_connection_prob", &neat::NeatParams::weight_connection_prob},
    {"neat.weight_perturb_power", &neat::NeatParams::weight_perturb_power},
    {"neat.weight_init_range", &neat::NeatParams::weight_init_range},
    {"neat.weight_max", &neat::NeatParams::weight_max},
    {"neat.add_node_prob", &neat::NeatParams::add_node_prob},
    {"neat.add_connection_prob", &neat::NeatParams::add_connection_prob},
    {"neat.toggle_enable_prob", &neat::NeatParams::toggle_enable_prob},
    {"neat.delete_connection_prob", &neat::NeatParams::delete_connection_prob},
};

}  // namespace

void appendNeatBoundDefaults(std::vector<BoundDefault>& out) {
  appendBoundDefaults<neat::NeatParams>(kNeatFields, out);
}

neat::NeatParams neatParamsFrom(const Config& c, int inputs) {
  neat::NeatParams p;
  bindFields<neat::NeatParams>(c, kNeatFields, p);
  p.inputs = inputs;
  p.outputs = kPilotOutputs;
  const auto f = neat::activationFromName(c.getString("neat.activation"));
  if (!f) {
    throw ConfigError("neat.activation: '" + c.getString("neat.activation") +
                      "' is not one of steepened_sigmoid, sigmoid, gaussian, tanh, relu, identity");
  }
  p.activation = *f;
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
  try {
    s.fcs = parseFcList(fc);
    const auto reflight = c.getString("train.reflight_fc");
    if (!reflight.empty()) s.reflight_fcs = parseFcList(reflight);
  } catch (const UsageError& e) {
    throw ConfigError(e.what());
  }
  s.reflight_top = c.getInt("train.reflight_top");
  s.reflight_every = c.getInt("train.reflight_every");
  if (!s.reflight_fcs.empty() && s.reflight_fcs.front().kind == FcAddress::Kind::Loopback) {
    throw ConfigError(
        "train.reflight_fc: the re-flights go to FCs outside the loopback (serial:, tcp:, "
        "betaflight-sitl, inav-sitl)");
  }
  if (!s.reflight_fcs.empty() && fliesOnBench(s)) {
    throw ConfigError("train.reflight_fc re-flies loopback training on a bench; train.fc is " + fc +
                      ", already a bench");
  }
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

bool fliesOnBench(const TrainingSetup& s) {
  return !s.fcs.empty() && s.fcs.front().kind != FcAddress::Kind::Loopback;
}

int workersFor(const TrainingSetup& s, int threads) {
  return fliesOnBench(s) ? static_cast<int>(s.fcs.size()) : std::max(1, threads);
}

TrainingSetup withFcs(const TrainingSetup& s, std::vector<FcAddress> fcs) {
  TrainingSetup t = s;
  t.fcs = std::move(fcs);
  t.reflight_fcs.clear();
  return t;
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
