#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_common.hpp"
#include "interrupt.hpp"
#include "live_report.hpp"
#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/host/training/trainer.hpp"
#include "report_options.hpp"

#ifdef NEATPILOT_HAVE_MPI
#include "neatpilot/mpi/mpi_farm.hpp"
#endif

namespace cli {
namespace {

std::string minutesSeconds(double s) {
  char buf[32];
  const int total = static_cast<int>(s + 0.5);
  std::snprintf(buf, sizeof buf, "%d:%02d", total / 60, total % 60);
  return buf;
}

struct TrainArgs {
  CommonOptions common;
  std::string out, resume, fc;
  int threads = 0, generations = 0, serve = -1;
  bool mpi = false;
  double mpi_deadline_s = 300;
  std::int64_t seed = -1;
  report::ReportSources report_sources;
};

TrainArgs parseTrainArgs(int argc, char** argv) {
  TrainArgs a;
  po::options_description desc("train options");
  addCommonOptions(desc, a.common);
  addSitlOption(desc, a.common);
  addReportOptions(desc, a.report_sources);
  desc.add_options()("out", po::value(&a.out), "run directory to create")(
      "resume", po::value(&a.resume), "continue the run in this directory from its checkpoint")(
      "seed", po::value(&a.seed), "run seed (train.seed): decides the whole run")(
      "threads", po::value(&a.threads),
      "worker threads (default: all cores); results do not depend on it")(
      "generations", po::value(&a.generations),
      "generations in total (train.generations); with --resume it may extend the run")(
      "fc", po::value(&a.fc),
      "FC backend of every episode (train.fc, default loopback); a comma-separated list is a "
      "bench: one worker per FC, --threads aside")(
      "serve", po::value(&a.serve),
      "serve the live report page on 127.0.0.1:PORT while training (0: any free port)")(
      "mpi", po::bool_switch(&a.mpi),
      "spread the episodes over the processes of mpirun or srun; rank 0 trains, writes the run")(
      "mpi-deadline", po::value(&a.mpi_deadline_s),
      "seconds a worker process may take for its part of a batch before it is dropped (300)");
  const auto vm = parse(argc, argv, desc);
  if (helpShown(
          a.common,
          "usage: neatpilot train --config configs/experiments/FILE.ini --out DIR [--seed N] "
          "[--threads N] [--generations N]\n"
          "       neatpilot train --resume DIR [--threads N] [--generations N]\n"
          "  --serve PORT: watch it at http://127.0.0.1:PORT/ (the champion replayed in 3-D)\n"
          "  mpirun -n N neatpilot train ... --mpi: the same run, its episodes on N processes",
          desc))
    return a;
  requireGiven(vm, "seed", a.seed >= 0, "0 or more");
  requireGiven(vm, "threads", a.threads >= 1 && a.threads <= kMaxThreads, "1 .. 1024");
  requireGiven(vm, "generations", a.generations >= 1, "at least 1");
  requireGiven(vm, "serve", a.serve >= 0 && a.serve <= 65535, "0 .. 65535");
  requireGiven(vm, "mpi-deadline", a.mpi_deadline_s > 0, "above 0");
  checkReportOptions(vm, a.report_sources);
  if (a.serve < 0 && (vm.count("telemetry") || vm.count("title"))) {
    throw host::UsageError("--telemetry and --title belong to --serve");
  }
  if (a.out.empty() == a.resume.empty()) {
    throw host::UsageError("give either --out DIR (a new run) or --resume DIR");
  }
  if (!a.out.empty() && std::filesystem::exists(a.out) && !std::filesystem::is_directory(a.out)) {
    throw host::UsageError("--out " + a.out + " is a file; a run needs a directory of its own");
  }
  return a;
}

void printGeneration(const host::GenerationReport& r) {
  const auto& s = r.stats;
  std::fprintf(stderr,
               "gen %3d/%d  best %8.1f  mean %8.1f  succeeded %2d  completed %2d  species %2d  "
               "complexity %5.1f  %5.1f s  ETA %s\n",
               s.generation + 1, r.generations_total, s.best_fitness, s.mean_fitness,
               r.tally.succeeded, r.tally.completed, s.species, s.mean_complexity, r.wall_s,
               minutesSeconds(r.eta_s).c_str());
  if (!r.reflights.empty()) {
    const auto& best = r.reflights.front();
    std::fprintf(stderr, "          re-flown on the bench: best %8.1f there (loopback %8.1f)\n",
                 best.bench_fitness, best.loopback_fitness);
  }
}

// The configuration of a new run (empty for a resumed one, which keeps its own) and the
// options of train()
host::Config prepareRun(TrainArgs& a, host::TrainOptions& o) {
  host::Config config;
  if (!a.resume.empty()) {
    if (!a.common.config_files.empty() || !a.common.overrides.empty() || a.seed >= 0 ||
        !a.fc.empty()) {
      throw host::UsageError("a resumed run keeps its own " + a.resume +
                             "/config.ini: drop --config, --set, --seed and --fc");
    }
    setUp(a.common);
    o.out_dir = a.resume;
    o.resume = true;
  } else {
    config = setUp(a.common);
    if (a.seed >= 0) config.set("train.seed", std::to_string(a.seed), "--seed");
    if (!a.fc.empty()) config.set("train.fc", a.fc, "--fc");
    auto targets = host::parseFcList(config.getString("train.fc"));
    if (const auto& reflight = config.getString("train.reflight_fc"); !reflight.empty()) {
      for (auto& fc : host::parseFcList(reflight)) targets.push_back(std::move(fc));
    }
    host::resolveFcModel(config, targets);
    // recorded in the run's config.ini, so that a resumed run ends where this one would
    if (a.generations > 0) {
      config.set("train.generations", std::to_string(a.generations), "--generations");
      a.generations = 0;
    }
    o.out_dir = a.out;
  }
  const unsigned cores = std::thread::hardware_concurrency();
  o.threads = a.threads > 0 ? a.threads : static_cast<int>(cores > 0 ? cores : 1);
  o.generations = a.generations;
  o.stop = &interruptFlag();
  if (!a.common.json) o.on_generation = printGeneration;
  return config;
}

void logStart(const host::Config& run_config, const host::TrainOptions& o) {
  const auto fcs = host::parseFcList(run_config.getString("train.fc"));
  const char* resuming = o.resume ? " (resuming)" : "";
  if (fcs.front().kind != host::FcAddress::Kind::Loopback) {
    spdlog::info("train: {} on a bench of {} FC{}, one episode on each at a time{}", o.out_dir,
                 fcs.size(), fcs.size() == 1 ? "" : "s", resuming);
  } else {
    spdlog::info("train: {} with {} threads{}", o.out_dir, o.threads, resuming);
  }
}

void printResult(const host::TrainResult& r, const host::TrainOptions& o, bool json) {
  const nlohmann::json j{
      {"dir", o.out_dir},
      {"interrupted", r.interrupted},
      {"generations", r.generations_done},
      {"evaluations", r.evaluations},
      {"champion_generation",
       r.champion_generation < 1 ? nlohmann::json(nullptr) : nlohmann::json(r.champion_generation)},
      {"champion_fitness", r.champion_fitness},
      {"champion_replay_fitness", r.champion_breakdown.total},
      {"champion_succeeded", r.champion_breakdown.succeeded},
      {"last_generation_succeeded", r.last_succeeded},
      {"wall_s", r.wall_s}};
  if (json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::cout << (r.interrupted ? "interrupted" : "done") << " after " << r.generations_done
            << " generations, " << r.evaluations << " episodes, " << minutesSeconds(r.wall_s)
            << " wall\n"
            << (r.champion_generation < 1
                    ? std::string("champion   none yet (no generation had ended)")
                    : "champion   fitness " + host::shortestText(r.champion_fitness) +
                          " (generation " + std::to_string(r.champion_generation) + ")")
            << (r.interrupted || r.champion_generation < 1 ? ""
                : r.champion_breakdown.succeeded           ? ", succeeds in its replay"
                                                           : ", fails in its replay")
            << "\n"
            << "run        " << o.out_dir << (r.interrupted ? " (continue with --resume)" : "")
            << "\n";
}

std::unique_ptr<LiveReport> liveReport(const TrainArgs& a, const host::TrainOptions& o) {
  if (a.serve < 0) return nullptr;
  report::LiveServerOptions live_options;
  live_options.port = a.serve;
  live_options.sources = a.report_sources;
  live_options.sources.run_dirs = {o.out_dir};
  return std::make_unique<LiveReport>(live_options, o.stop);
}

}  // namespace

int runTrain(int argc, char** argv) {
  auto a = parseTrainArgs(argc, argv);
  if (a.common.help) return 0;
  host::TrainOptions o;
  const host::Config config = prepareRun(a, o);
  const auto run_config = o.resume ? host::runConfig(o.out_dir) : config;
  if (a.mpi) {
    // every rank reads the same arguments, so each refuses this alike before MPI starts
    const auto fc_name = run_config.getString("train.fc");
    if (fc_name != "loopback") {
      throw host::UsageError("--mpi flies its episodes on the loopback; train.fc is " + fc_name);
    }
  }
#ifdef NEATPILOT_HAVE_MPI
  std::unique_ptr<npmpi::MpiWorld> world;
  if (a.mpi) {
    world = std::make_unique<npmpi::MpiWorld>(argc, argv);
    // the other ranks only fly: the configuration comes from rank 0 with the first message
    if (world->rank() > 0) return npmpi::runWorker(*world, o.threads, o.stop);
    o.make_farm = [deadline_s = a.mpi_deadline_s, s = world.get()](host::LocalFarm& pool,
                                                                   const std::string& ini) {
      return std::make_unique<npmpi::MpiFarm>(*s, pool, ini, npmpi::MpiFarmOptions{deadline_s});
    };
  }
#else
  if (a.mpi) {
    throw host::UsageError(
        "this neatpilot was built without MPI: install libopenmpi-dev (bash .ci/install-deps) "
        "and build again");
  }
#endif
  logStart(run_config, o);
  const auto live = liveReport(a, o);
#ifdef NEATPILOT_HAVE_MPI
  host::TrainResult r;
  try {
    r = host::train(config, o);
  } catch (const std::exception& e) {
    // the worker ranks wait for rank 0: without it they would wait for ever
    if (!world) throw;
    std::cerr << "neatpilot train: " << e.what() << std::endl;
    npmpi::MpiWorld::abortAll(1);
  }
#else
  const auto r = host::train(config, o);
#endif
  printResult(r, o, a.common.json);
  return r.interrupted ? 130 : 0;
}

}  // namespace cli
