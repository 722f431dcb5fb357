// What every episode of a training run shares, built once from the configuration and read by
// all workers: the episode conditions, fitness weights, pilot I/O, NEAT params, and how a
// genome's episodes become one fitness.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "neatpilot/host/config/config.hpp"
#include "neatpilot/host/episode/episode.hpp"
#include "neatpilot/host/episode/genome_pilot.hpp"
#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/host/fc/fc_settings.hpp"
#include "neatpilot/neat/params.hpp"

namespace host {

/// How a genome's K episode fitnesses become one: their mean, their minimum, or a quantile
/// (linear interpolation between order statistics).
enum class Aggregate { Mean, Min, Quantile };

struct AggregateSpec {
  Aggregate kind = Aggregate::Mean;
  double quantile = 0.25;
};

double aggregateFitness(std::span<const double> episodes, const AggregateSpec& a);

/// How many episodes each part of a generation flies.
struct EpisodeCounts {
  // common random numbers: every genome of a generation flies the same `trials` episodes
  int trials = 1;
  // staged: every genome flies the first trial, only this share of them (the best there, at
  // least validation_top) the others; 1 flies every genome on every trial
  double staged_keep = 1;
  // a curriculum: the first `short_generations` generations fly episodes of `short_episode_s`
  // (0: every generation flies the full length); validation always flies the full length
  double short_episode_s = 0;
  int short_generations = 0;
  // held out: the best `validation_top` genomes of each generation fly `validation_episodes`
  // fixed episodes that training never sees; the champion is the best of them there
  int validation_episodes = 0;
  int validation_top = 5;
  // hybrid: the best `reflight_top` genomes of every `reflight_every`th generation fly its
  // training episodes again on the setup's reflight_fcs
  int reflight_top = 1;
  int reflight_every = 1;  // generations
};

struct TrainingSetup {
  Config config;
  EpisodeConditions conditions;
  FcSettings fc;  // how each worker opens its FC
  PilotIo io;
  neat::NeatParams neat;
  // `loopback` alone, or a bench: one worker per FC, each flying one episode at a time
  std::vector<FcAddress> fcs;
  // hybrid: the re-flights' FCs (empty: none), so that the loopback's and the firmware's fitness
  // stand together
  std::vector<FcAddress> reflight_fcs;
  // train.crown = reflight: the champion is the re-flown genome with the best bench fitness, not
  // the loopback's best
  bool crown_by_reflight = false;
  EpisodeCounts episodes;
  AggregateSpec aggregate;
  std::uint64_t seed = 1;
};

/// Throws ConfigError for anything the run could not use. `fc` is an FC list (parseFcList).
TrainingSetup trainingSetupFrom(const Config& c, const std::string& fc);

/// True when the episodes fly on FCs outside this process (a bench), each its own worker.
bool fliesOnBench(const TrainingSetup& s);
/// Workers of a pool for `s`: `threads` on the loopback, one per FC on a bench.
int workersFor(const TrainingSetup& s, int threads);
/// The same run's setup with its episodes on `fcs` (the re-flights' bench).
TrainingSetup withFcs(const TrainingSetup& s, std::vector<FcAddress> fcs);
/// The NEAT parameters of [neat], sized for `inputs` network inputs and the four sticks.
neat::NeatParams neatParamsFrom(const Config& c, int inputs);

/// The seed of training episode `trial` of a generation: the same for every genome in it, and
/// for whichever worker flies it.
std::uint64_t trainingEpisodeSeed(std::uint64_t run_seed, int generation, int trial);
/// The seed of validation episode `index`: fixed for the run, drawn from a stream of its own so
/// that no training episode shares it.
std::uint64_t validationEpisodeSeed(std::uint64_t run_seed, int index);
std::vector<std::uint64_t> validationEpisodeSeeds(const TrainingSetup& s);

}  // namespace host
