#include <spdlog/spdlog.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cli_common.hpp"
#include "neatpilot/fwexport/run_program.hpp"
#include "neatpilot/host/benchmarks/bench_closed_loop.hpp"
#include "neatpilot/host/benchmarks/bench_mpi.hpp"
#include "neatpilot/host/benchmarks/bench_msp.hpp"
#include "neatpilot/host/benchmarks/bench_neat.hpp"
#include "neatpilot/host/benchmarks/bench_physics.hpp"
#include "neatpilot/host/benchmarks/machine_info.hpp"
#include "neatpilot/host/config/sim_config.hpp"
#include "neatpilot/host/episode/genome_pilot.hpp"
#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/sim/ode_floor.hpp"

namespace cli {

namespace {

// "1,2,4" (from 1, rising); empty: the powers of two below the cores, and the cores (at least 2)
std::vector<int> mpiRanks(const std::string& text, int cores) {
  std::vector<int> ranks;
  if (text.empty()) {
    for (int n = 1; n < std::max(2, cores); n *= 2) ranks.push_back(n);
    ranks.push_back(std::max(2, cores));
    return ranks;
  }
  for (std::size_t pos = 0; pos <= text.size();) {
    const auto comma = std::min(text.find(',', pos), text.size());
    const std::string item = text.substr(pos, comma - pos);
    pos = comma + 1;
    int n = 0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), n);
    if (ec != std::errc() || end != item.data() + item.size() || n < 1 ||
        (!ranks.empty() && n <= ranks.back())) {
      throw host::UsageError("--mpi-ranks " + text + ": give rising process counts, e.g. 1,2,4");
    }
    ranks.push_back(n);
  }
  if (ranks.front() != 1) {
    throw host::UsageError("--mpi-ranks " + text +
                           ": start from 1, the count efficiency is against");
  }
  return ranks;
}

constexpr const char* kParts[] = {"msp",   "physics", "closed_loop", "network", "xor",
                                  "poles", "export",  "train",       "mpi"};

void checkParts(const std::string& only) {
  for (std::size_t pos = 0; pos < only.size();) {
    const auto comma = std::min(only.find(',', pos), only.size());
    const std::string part = only.substr(pos, comma - pos);
    pos = comma + 1;
    if (std::find(std::begin(kParts), std::end(kParts), part) == std::end(kParts)) {
      throw host::UsageError("--only " + only + ": '" + part +
                             "' is not a part; use msp, physics, closed_loop, network, xor, "
                             "export, train, mpi");
    }
  }
}

// the closed loop at the configured FC rate and at 500 Hz (INAV's loops run at 500 Hz to
// 1 kHz), and the floor in the same run: a bare ODE body stepped as often, with nothing else
void benchLoops(const host::Config& config, double loop_seconds, double dt_s, nlohmann::json& out) {
  spdlog::info("bench: closed loop over the loopback, {} simulated s", loop_seconds);
  out.update(host::toJson(host::benchClosedLoop(config, loop_seconds)));
  auto half_rate = config;
  half_rate.set("fc.loop_hz", "500", "bench");
  const auto fc500 = host::benchClosedLoop(half_rate, loop_seconds);
  out["closed_loop_x_realtime_fc500hz"] = fc500.x_realtime;
  out["closed_loop_step_ns_fc500hz"] = fc500.step_ns;
  const double floor_wall = sim::odeFloorWallSeconds(loop_seconds, dt_s);
  const double floor_x = loop_seconds / floor_wall;
  out["ode_floor_x_realtime"] = floor_x;
  out["ode_floor_step_ns"] = floor_wall * 1e9 / (loop_seconds / dt_s);
  out["closed_loop_vs_ode_floor"] = out["closed_loop_x_realtime"].get<double>() / floor_x;
}

// as pilots run by default (neat.propagation), and in order beside it
void benchNetworks(const host::Config& config, bool quick, nlohmann::json& out) {
  spdlog::info("bench: network activation");
  const auto options = host::pilotIoFrom(config).network;
  const std::uint64_t activations = quick ? 200000 : 2000000;
  out.update(host::benchNetwork(10, activations, options));
  auto in_order = options;
  in_order.propagation = neat::Propagation::InOrder;
  out["network_activation_in_order_ns"] =
      host::benchNetwork(10, activations, in_order)["network_activation_ns"];
}

void benchTrain(const host::Config& config, bool quick, nlohmann::json& out) {
  const unsigned cores = std::thread::hardware_concurrency();
  const int threads = static_cast<int>(cores > 0 ? cores : 1);
  const int generations = quick ? 5 : 100;
  spdlog::info("bench: training, population {}, {} generations, {} threads",
               config.getInt("neat.population_size"), generations, threads);
  const auto training = host::benchTraining(config, generations, threads);
  out.update(training);
  if (!quick && config.getInt("neat.population_size") == 40) {
    out["train_paper_run_s"] = training["train_run_s"];
  }
}

void benchMpi(const host::Config& config, bool quick, const std::vector<int>& ranks,
              nlohmann::json& out) {
  host::MpiScalingOptions m;
  m.neatpilot = std::filesystem::read_symlink("/proc/self/exe").string();
  m.generations = quick ? 2 : 12;
  m.rounds = quick ? 1 : 3;
  m.ranks = ranks;
#ifdef NEATPILOT_HAVE_MPI
  if (!fwexport::onPath(m.mpirun)) {
    out["mpi_skipped"] = "no mpirun on PATH (Debian's openmpi-bin)";
    return;
  }
  spdlog::info("bench: train --mpi, population {}, {} generations, {} rounds of 1..{} ranks",
               config.getInt("neat.population_size"), m.generations, m.rounds, ranks.back());
  try {
    out.update(host::benchMpiScaling(config, m));
  } catch (const std::runtime_error& e) {
    // the figures measured before are kept and printed; the run still fails
    out["mpi_failed"] = e.what();
    spdlog::error("{}", e.what());
  }
#else
  (void)config;
  out["mpi_skipped"] = "built without MPI (libopenmpi-dev)";
#endif
}

}  // namespace

int runBench(int argc, char** argv) {
  CommonOptions common;
  bool quick = false;
  std::string only, mpi_ranks;
  po::options_description desc("bench options");
  addCommonOptions(desc, common);
  desc.add_options()("quick", po::bool_switch(&quick),
                     "a short pass (a tenth of the work) for smoke tests")(
      "only", po::value(&only),
      "comma list of parts to run: msp, physics, closed_loop, network, xor, poles, export, "
      "train, mpi")(
      "mpi-ranks", po::value(&mpi_ranks),
      "mpi: the process counts to compare, from 1 (default 1, 2, 4, ... and the cores)");
  parse(argc, argv, desc);
  if (helpShown(
          common,
          "usage: neatpilot bench [--quick]\n\nPrints one JSON object; units are in the key names.",
          desc))
    return 0;
  checkParts(only);
  const unsigned hardware_threads = std::thread::hardware_concurrency();
  const auto ranks = mpiRanks(mpi_ranks, static_cast<int>(std::max(1u, hardware_threads)));
  auto config = setUp(common);
  const double scale = quick ? 0.1 : 1.0;
  const auto frames = std::max<std::uint64_t>(
      static_cast<std::uint64_t>(config.getInt("bench.msp_frames") * scale), 1000);
  const double physics_seconds = std::max(1.0, config.getDouble("bench.physics_seconds") * scale);
  const double loop_seconds = std::max(45.0, config.getDouble("bench.closed_loop_seconds") * scale);
  const auto model = host::airframeModelFrom(config);
  const auto env = host::environmentFrom(config);
  const auto wanted = [&](const char* part) {
    if (only.empty()) return true;
    const std::string list = "," + only + ",";
    return list.find(std::string(",") + part + ",") != std::string::npos;
  };
  nlohmann::json out;
  out["machine"] = host::machineInfo();
  out["airframe"] = model.spec.name;
  if (wanted("msp")) {
    spdlog::info("bench: MSP codec, {} frames per pass", frames);
    out.update(host::toJson(host::benchMsp(frames)));
  }
  if (wanted("physics")) {
    spdlog::info("bench: physics, {} simulated s per thread at dt {} s", physics_seconds,
                 model.dt_s);
    out.update(host::toJson(host::benchPhysics(model, env, physics_seconds)));
  }
  if (wanted("closed_loop")) benchLoops(config, loop_seconds, model.dt_s, out);
  if (wanted("network")) benchNetworks(config, quick, out);
  const int xor_seeds = quick ? 10 : 50;
  if (wanted("xor")) {
    spdlog::info("bench: XOR, population 150, {} seeds", xor_seeds);
    out.update(host::benchXor(xor_seeds));
  }
  if (wanted("poles")) {
    const int dpv_runs = quick ? 3 : 20, dpnv_runs = quick ? 1 : 20;
    spdlog::info("bench: double-pole balancing, {} runs with velocities, {} without", dpv_runs,
                 dpnv_runs);
    out.update(host::benchPoles(dpv_runs, dpnv_runs));
  }
  if (wanted("export")) {
    spdlog::info("bench: export of a 30-hidden-node, 200-connection network");
    out.update(host::benchExport());
  }
  if (wanted("train")) benchTrain(config, quick, out);
  if (wanted("mpi")) benchMpi(config, quick, ranks, out);
  out["peak_rss_mb"] = host::peakRssMb();
  std::cout << out.dump(2) << "\n";
  return out.contains("mpi_failed") ? 1 : 0;
}

}  // namespace cli
