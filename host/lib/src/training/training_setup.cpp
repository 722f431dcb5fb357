#include "neatpilot/host/training/training_setup.hpp"

#include <algorithm>
#include <stdexcept>

#include "neatpilot/host/config/settings_binding.hpp"
#include "neatpilot/host/config/sim_config.hpp"
#include "neatpilot/sim/rng.hpp"

namespace host {
namespace {

constexpr FieldSetting<neat::NeatParams> kNeatFields[] = {
    {"neat.population_size", &neat::NeatParams::population_size, 2, 100000, "genomes",
     "genomes per generation (the quadcopter paper: 40)"},
    {"neat.per_node_activation", &neat::NeatParams::per_node_activation,
     "hidden nodes may carry their own activation function"},
    {"neat.mutate_activation_prob", &neat::NeatParams::mutate_activation_prob, 0, 1, "",
     "with per_node_activation: chance an offspring changes one hidden node's function"},
    {"neat.recurrent", &neat::NeatParams::recurrent,
     "let add-connection close cycles (read with a one-step delay)"},
    {"neat.excess_coefficient", &neat::NeatParams::excess_coefficient, 0, 100, "",
     "c1 of the distance"},
    {"neat.disjoint_coefficient", &neat::NeatParams::disjoint_coefficient, 0, 100, "",
     "c2 of the distance"},
    {"neat.weight_coefficient", &neat::NeatParams::weight_coefficient, 0, 100, "",
     "c3 of the distance (mean weight difference of matching genes)"},
    {"neat.compatibility_threshold", &neat::NeatParams::compatibility_threshold, 0.01, 1000, "",
     "speciation distance threshold (the start value when target_species > 0)"},
    FieldSetting<neat::NeatParams>{
        "neat.target_species", &neat::NeatParams::target_species, 0, 100000, "species",
        "steer the threshold towards this species count (0: fixed threshold)"}
        .withDefault("5"),
    {"neat.threshold_step", &neat::NeatParams::threshold_step, 0, 1000, "",
     "the dynamic threshold's change per generation"},
    {"neat.threshold_min", &neat::NeatParams::threshold_min, 0.001, 1000, "",
     "the dynamic threshold's floor"},
    {"neat.normalise_below_genes", &neat::NeatParams::normalise_below_genes, 1, 100000, "genes",
     "N = 1 in the distance when both genomes have fewer genes"},
    {"neat.stagnation_generations", &neat::NeatParams::stagnation_generations, 1, 100000,
     "generations", "a species not improving this long stops reproducing"},
    {"neat.protected_species", &neat::NeatParams::protected_species, 0, 1000, "species",
     "the best species by best-ever fitness never die of stagnation"},
    {"neat.ties_prefer_smaller", &neat::NeatParams::ties_prefer_smaller,
     "parents of equal fitness: the smaller alone passes on its unmatched genes (NEAT's reference "
     "code); false: the first's all and half of the other's"},
    {"neat.population_stagnation_generations", &neat::NeatParams::population_stagnation_generations,
     0, 100000, "generations",
     "when the best genome has not improved for this long, only the two best species reproduce "
     "(the NEAT paper: 20; 0: off)"},
    {"neat.elitism_min_species_size", &neat::NeatParams::elitism_min_species_size, 1, 100000,
     "genomes", "species at least this big pass their champion on unchanged (paper: more than 5)"},
    {"neat.survival_threshold", &neat::NeatParams::survival_threshold, 0.01, 1, "",
     "fraction of each species (best first) allowed to breed"},
    {"neat.mutate_only_prob", &neat::NeatParams::mutate_only_prob, 0, 1, "",
     "offspring made by mutation alone, without crossover"},
    {"neat.mate_only_prob", &neat::NeatParams::mate_only_prob, 0, 1, "",
     "chance a crossover offspring is not mutated"},
    {"neat.interspecies_mate_prob", &neat::NeatParams::interspecies_mate_prob, 0, 1, "",
     "chance a crossover takes its second parent from another species"},
    {"neat.disable_inherit_prob", &neat::NeatParams::disable_inherit_prob, 0, 1, "",
     "a gene disabled in either parent is disabled in the child with this chance"},
    {"neat.weight_mutate_prob", &neat::NeatParams::weight_mutate_prob, 0, 1, "",
     "chance an offspring's weights are mutated"},
    {"neat.weight_perturb_prob", &neat::NeatParams::weight_perturb_prob, 0, 1, "",
     "per weight: perturbed with this chance, else replaced"},
    {"neat.weight_connection_prob", &neat::NeatParams::weight_connection_prob, 0, 1, "",
     "per connection: its weight is mutated when the genome's weights are (paper: all)"},
    {"neat.weight_perturb_power", &neat::NeatParams::weight_perturb_power, 0, 100, "",
     "a perturbed weight moves uniformly within +-this"},
    {"neat.weight_init_range", &neat::NeatParams::weight_init_range, 0.001, 100, "",
     "initial and replacement weights are uniform in +-this"},
    {"neat.weight_max", &neat::NeatParams::weight_max, 0.001, 1000, "",
     "weights are clamped to +-this"},
    {"neat.add_node_prob", &neat::NeatParams::add_node_prob, 0, 1, "",
     "chance an offspring splits a connection with a new node"},
    {"neat.add_connection_prob", &neat::NeatParams::add_connection_prob, 0, 1, "",
     "chance an offspring gains a connection (NEAT paper, small populations)"},
    {"neat.toggle_enable_prob", &neat::NeatParams::toggle_enable_prob, 0, 1, "",
     "chance an offspring flips one connection's enabled flag"},
    {"neat.delete_connection_prob", &neat::NeatParams::delete_connection_prob, 0, 1, "",
     "chance an offspring loses a connection (not in the paper)"},
};

constexpr FieldSetting<EpisodeCounts> kEpisodeCountFields[] = {
    {"train.trials", &EpisodeCounts::trials, 1, 1000, "episodes",
     "episodes per genome; every genome of a generation meets the same ones"},
    {"train.short_episode_s", &EpisodeCounts::short_episode_s, 0, 36000, "s",
     "curriculum: the length of the episodes of the first train.short_generations generations "
     "(0: every generation flies scenario.duration_s); validation flies the full length"},
    {"train.short_generations", &EpisodeCounts::short_generations, 0, 100000, "generations",
     "curriculum: how many generations, from the first, fly train.short_episode_s"},
    {"train.staged_keep", &EpisodeCounts::staged_keep, 0, 1, "",
     "staged evaluation: the share of genomes, best on the first trial, that fly the other "
     "trials (at least validation_top); the rest rank below them on that one (1: off)"},
    {"train.reflight_top", &EpisodeCounts::reflight_top, 1, 100000, "genomes",
     "hybrid: how many of each generation's best genomes re-fly on train.reflight_fc"},
    {"train.reflight_every", &EpisodeCounts::reflight_every, 1, 100000, "generations",
     "hybrid: re-fly on the bench every this many generations (real-time flights are slow: 45 s "
     "episodes at 1x)"},
    {"train.validation_episodes", &EpisodeCounts::validation_episodes, 0, 10000, "episodes",
     "held-out episodes, the same all run, that pick the champion (0: training picks)"},
    {"train.validation_top", &EpisodeCounts::validation_top, 0, 100000, "genomes",
     "the best genomes of each generation by training fitness that fly validation"},
};
constexpr FieldSetting<AggregateSpec> kAggregateFields[] = {
    {"train.aggregate_quantile", &AggregateSpec::quantile, 0, 1, "",
     "with aggregate = quantile: this quantile of the episode fitnesses"},
};

}  // namespace

void appendTrainingSettings(std::vector<SettingSpec>& out) {
  appendFieldSettings<neat::NeatParams>(kNeatFields, out);
  appendFieldSettings<EpisodeCounts>(kEpisodeCountFields, out);
  appendFieldSettings<AggregateSpec>(kAggregateFields, out);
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
  s.fc = fcSettingsFrom(c);  // rejects a bad [fc] tune before any episode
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
  bindFields<EpisodeCounts>(c, kEpisodeCountFields, s.episodes);
  if (!s.reflight_fcs.empty() && s.reflight_fcs.front().kind == FcAddress::Kind::Loopback) {
    throw ConfigError(
        "train.reflight_fc: the re-flights go to FCs outside the loopback (serial:, tcp:, "
        "betaflight-sitl, inav-sitl)");
  }
  if (!s.reflight_fcs.empty() && fliesOnBench(s)) {
    throw ConfigError("train.reflight_fc re-flies loopback training on a bench; train.fc is " + fc +
                      ", already a bench");
  }
  const std::string crown = c.getString("train.crown");
  if (crown != "loopback" && crown != "reflight") {
    throw ConfigError("train.crown: '" + crown + "' is not loopback or reflight");
  }
  s.crown_by_reflight = crown == "reflight";
  if (s.crown_by_reflight && s.reflight_fcs.empty()) {
    throw ConfigError(
        "train.crown = reflight crowns by the re-flights: give train.reflight_fc the FCs that "
        "re-fly");
  }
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
  bindFields<AggregateSpec>(c, kAggregateFields, s.aggregate);
  if (s.episodes.validation_episodes > 0 && s.episodes.validation_top < 1) {
    throw ConfigError("train.validation_top must be at least 1 when train.validation_episodes > 0");
  }
  s.seed = static_cast<std::uint64_t>(c.getInt("train.seed"));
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
  for (int v = 0; v < s.episodes.validation_episodes; ++v)
    seeds.push_back(validationEpisodeSeed(s.seed, v));
  return seeds;
}

}  // namespace host
