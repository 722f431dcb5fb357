// XOR, the NEAT paper's first check of the method and the library's example task (written on
// evolve(), as a user would write theirs): counted the way the paper counts it
// (a run is solved by the first network that classifies all four cases, and its cost is
// population * (generations before) + its index in the generation).
#pragma once

#include <cstdint>
#include <vector>

#include "neatpilot/neat/genome.hpp"
#include "neatpilot/neat/network.hpp"
#include "neatpilot/neat/params.hpp"

namespace neat {

/// The paper's XOR setting: population 150, two inputs plus bias, one output.
NeatParams xorParams();

/// (4 - sum |error|)^2 over the four cases; `solved` when every output is on the right side of 0.5.
/// Synchronous networks get each case for as many steps as they have nodes (a signal crosses one
/// connection per step), from a reset state.
double xorFitness(const Genome& g, bool& solved, NetworkOptions network = {});

struct XorRun {
  bool solved = false;
  int generations = 0;           // generations evaluated, the solving one included
  std::int64_t evaluations = 0;  // as the paper counts them
  int hidden_nodes = 0;          // of the solution
  int enabled_connections = 0;
};

XorRun runXor(const NeatParams& params, std::uint64_t seed, int max_generations,
              NetworkOptions network = {});

struct XorSummary {
  int runs = 0, failures = 0;
  double mean_evaluations = 0, mean_generations = 0, mean_hidden = 0;
  std::int64_t worst_evaluations = 0;
};
XorSummary summariseXor(const std::vector<XorRun>& runs);

}  // namespace neat
