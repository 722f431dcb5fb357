// Benchmarks of the NEAT core and of training: network activation, XOR as the paper counts it,
// and a paper-sized training run.
#pragma once

#include <nlohmann/json.hpp>

#include "neatpilot/host/config/config.hpp"
#include "neatpilot/neat/genome.hpp"
#include "neatpilot/neat/network.hpp"

namespace host {

/// A genome grown by mutation to `hidden` hidden nodes and at least `connections` enabled
/// connections (6 inputs, 4 outputs), for benchmarks and export tests.
neat::Genome syntheticGenome(int hidden, int connections, bool recurrent, std::uint64_t seed);
/// ns per activation of a 6-input, 4-output network with `hidden` hidden nodes.
nlohmann::json benchNetwork(int hidden, std::uint64_t activations,
                            const neat::NetworkOptions& options);
/// XOR over seeds 1..seeds with population 150.
nlohmann::json benchXor(int seeds);
/// Double-pole balancing on the library's defaults: with velocities over seeds 1..dpv_runs (at
/// most 200 generations), without over seeds 1..dpnv_runs (at most 150): runs solved, mean
/// evaluations of the solved, wall time.
nlohmann::json benchPoles(int dpv_runs, int dpnv_runs);
/// A training run with `config` in a temporary directory: wall time, episodes per second.
nlohmann::json benchTraining(const Config& config, int generations, int threads);
/// The exporter on a 30-hidden-node, 200-connection network: Cortex-M4 flash, RAM and
/// instructions per step when the ARM toolchain and QEMU are installed.
nlohmann::json benchExport();
/// Peak resident memory of this process so far.
double peakRssMb();

}  // namespace host
