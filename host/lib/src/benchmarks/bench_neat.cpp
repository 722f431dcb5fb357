#include "neatpilot/host/benchmarks/bench_neat.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <tuple>

#include "neatpilot/fwexport/codegen.hpp"
#include "neatpilot/fwexport/target_files.hpp"
#include "neatpilot/fwexport/verify.hpp"
#include "neatpilot/host/episode/genome_pilot.hpp"
#include "neatpilot/host/pilots/export_pilot.hpp"
#include "neatpilot/host/training/trainer.hpp"
#include "neatpilot/neat/network.hpp"
#include "neatpilot/neat/operators.hpp"
#include "neatpilot/neat/pole_balancing.hpp"
#include "neatpilot/neat/xor_experiment.hpp"

namespace host {

neat::Genome syntheticGenome(int hidden, int connections, bool recurrent, std::uint64_t seed) {
  neat::NeatParams p;
  p.inputs = 6;
  p.outputs = kPilotOutputs;
  p.recurrent = recurrent;
  p.add_connection_tries = 200;
  neat::Rng rng(seed);
  auto g = neat::initialGenome(p, 0, rng);
  neat::InnovationTracker t(neat::initialInnovationCount(p), neat::initialNodeCount(p));
  while (g.hiddenCount() < hidden) neat::mutateAddNode(g, p, t, rng);
  auto enabled = [&] {
    return std::count_if(g.connections.begin(), g.connections.end(),
                         [](const neat::ConnectionGene& c) { return c.enabled; });
  };
  for (int tries = 0; enabled() < connections && tries < 100 * connections; ++tries) {
    neat::mutateAddConnection(g, p, t, rng);
  }
  return g;
}

nlohmann::json benchNetwork(int hidden, std::uint64_t activations,
                            const neat::NetworkOptions& options) {
  const auto g = syntheticGenome(hidden, 4 * 7 + 5 * hidden, false, 1);
  neat::Network net(g, options);
  std::array<double, 6> in{0.01, -0.02, 0.49, 0.001, 0.002, -0.003};
  std::array<double, kPilotOutputs> out{};
  double sink = 0;
  double best = 1e300;
  for (int round = 0; round < 3; ++round) {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::uint64_t k = 0; k < activations; ++k) {
      in[0] = static_cast<double>(k & 7) * 0.01;  // inputs change, as in flight
      net.activate(in, out);
      sink += out[0];
    }
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  const auto enabled = g.complexity() - static_cast<int>(g.nodes.size());
  return {{"network_activation_ns", best * 1e9 / static_cast<double>(activations)},
          {"network_propagation", neat::propagationName(options.propagation)},
          {"network_hidden_nodes", g.hiddenCount()},
          {"network_connections", enabled},
          {"network_checksum", sink}};
}

nlohmann::json benchXor(int seeds) {
  std::vector<neat::XorRun> runs;
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 1; s <= seeds; ++s) {
    runs.push_back(neat::runXor(neat::xorParams(), static_cast<std::uint64_t>(s), 200));
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto sum = neat::summariseXor(runs);
  // the same seeds without the two published rules that are on by default (the tie rule and the
  // population-wide stagnation rule), in the same run
  auto without = neat::xorParams();
  without.ties_prefer_smaller = false;
  without.population_stagnation_generations = 0;
  std::vector<neat::XorRun> without_runs;
  for (int s = 1; s <= seeds; ++s)
    without_runs.push_back(neat::runXor(without, static_cast<std::uint64_t>(s), 200));
  const auto without_sum = neat::summariseXor(without_runs);
  // and with synchronous propagation (neat.propagation): each case gets as many steps as the
  // network has nodes
  std::vector<neat::XorRun> sync_runs;
  for (int s = 1; s <= seeds; ++s) {
    sync_runs.push_back(neat::runXor(neat::xorParams(), static_cast<std::uint64_t>(s), 200,
                                     {1.0, neat::Propagation::Synchronous}));
  }
  const auto sync_sum = neat::summariseXor(sync_runs);
  return {{"xor_without_published_rules_mean_evaluations", without_sum.mean_evaluations},
          {"xor_without_published_rules_failures", without_sum.failures},
          {"xor_synchronous_mean_evaluations", sync_sum.mean_evaluations},
          {"xor_synchronous_failures", sync_sum.failures},
          {"xor_runs", sum.runs},
          {"xor_failures", sum.failures},
          {"xor_mean_evaluations", sum.mean_evaluations},
          {"xor_worst_evaluations", sum.worst_evaluations},
          {"xor_mean_generations", sum.mean_generations},
          {"xor_mean_hidden_nodes", sum.mean_hidden},
          {"xor_wall_s", wall}};
}

nlohmann::json benchPoles(int dpv_runs, int dpnv_runs) {
  nlohmann::json out;
  for (const auto& [task, prefix, runs, generations] :
       {std::tuple{neat::PoleTask::WithVelocities, "dpv", dpv_runs, 200},
        std::tuple{neat::PoleTask::WithoutVelocities, "dpnv", dpnv_runs, 150}}) {
    const auto t0 = std::chrono::steady_clock::now();
    int solved = 0;
    double evaluations = 0, hidden = 0;
    std::int64_t worst = 0;
    for (int s = 1; s <= runs; ++s) {
      const auto r = neat::runDoublePole(task, neat::poleParams(task),
                                         static_cast<std::uint64_t>(s), generations);
      if (!r.solved) continue;
      ++solved;
      evaluations += static_cast<double>(r.evaluations);
      hidden += r.hidden_nodes;
      worst = std::max(worst, r.evaluations);
    }
    const std::string p = prefix;
    out[p + "_runs"] = runs;
    out[p + "_solved"] = solved;
    out[p + "_mean_evaluations"] = solved > 0 ? evaluations / solved : 0.0;
    out[p + "_worst_evaluations"] = worst;
    out[p + "_mean_hidden_nodes"] = solved > 0 ? hidden / solved : 0.0;
    out[p + "_wall_s"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return out;
}

nlohmann::json benchTraining(const Config& config, int generations, int threads) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("neatpilot_bench_train_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  TrainOptions o;
  o.out_dir = dir.string();
  o.threads = threads;
  o.generations = generations;
  const auto r = train(config, o);
  fs::remove_all(dir);
  return {
      {"train_run_s", r.wall_s},
      {"train_generations", r.generations_done},
      {"train_population", config.getInt("neat.population_size")},
      {"train_threads", threads},
      {"train_episodes_per_s", r.wall_s > 0 ? static_cast<double>(r.evaluations) / r.wall_s : 0},
      {"train_champion_fitness", r.champion_fitness},
      {"train_champion_succeeded", r.champion_breakdown.succeeded}};
}

nlohmann::json benchExport() {
  namespace fs = std::filesystem;
  const auto g = syntheticGenome(30, 200, true, 3);
  const fs::path dir =
      fs::temp_directory_path() / ("neatpilot_bench_export_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto spec = exportSpecFor(PilotIo{});
  const auto code = fwexport::generateC(neat::Network(g), spec);
  std::ofstream(dir / "np_net.h") << code.header;
  std::ofstream(dir / "np_net.c") << code.source;
  auto build = fwexport::HostBuild::compile(dir.string(), "np");
  fwexport::writeTestProgram(dir.string(), "np", build, fwexport::generateVectors(spec, 1000, 1));
  const auto m4 = fwexport::checkCortexM4(dir.string(), "np");
  nlohmann::json j{{"export_hidden_nodes", g.hiddenCount()},
                   {"export_connections", code.connections},
                   {"export_cortex_m4_ran", m4.ran}};
  if (m4.ran) {
    j["export_cortex_m4_flash_bytes"] = m4.flash_bytes;
    j["export_cortex_m4_instructions_per_step"] = m4.instructions_per_step;
    j["export_cortex_m4_bit_identical"] = m4.bit_identical;
  }
  fs::remove_all(dir);
  return j;
}

double peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux reports KiB
}

}  // namespace host
