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

}  // namespace

int runTrain(int argc, char** argv) {
  CommonOptions common;
  std::string out, resume, fc;
  int threads = 0, generations = 0, serve = -1;
  bool mpi = false;
  double mpi_deadline_s = 300;
  std::int64_t seed = -1;
  report::ReportSources report_sources;
  po::options_description desc("train options");
  addCommonOptions(desc, common);
  addSitlOption(desc, common);
  addReportOptions(desc, report_sources);
  desc.add_options()("out", po::value(&out), "run directory to create")(
      "resume", po::value(&resume), "continue the run in this directory from its checkpoint")(
      "seed", po::value(&seed), "run seed (train.seed): decides the whole run")(
      "threads", po::value(&threads),
      "worker threads (default: all cores); results do not depend on it")(
      "generations", po::value(&generations),
      "generations in total (train.generations); with --resume it may extend the run")(
      "fc", po::value(&fc),
      "FC backend of every episode (train.fc, default loopback); a comma-separated list is a "
      "bench: one worker per FC, --threads aside")(
      "serve", po::value(&serve),
      "serve the live report page on 127.0.0.1:PORT while training (0: any free port)")(
      "mpi", po::bool_switch(&mpi),
      "spread the episodes over the processes of mpirun or srun; rank 0 trains, writes the run")(
      "mpi-deadline", po::value(&mpi_deadline_s),
      "seconds a worker process may take for its part of a batch before it is dropped (300)");
  const auto vm = parse(argc, argv, desc);
  if (common.help) {
    printHelp(
        "usage: neatpilot train --config configs/experiments/FILE.ini --out DIR [--seed N] "
        "[--threads N] [--generations N]\n"
        "       neatpilot train --resume DIR [--threads N] [--generations N]\n"
        "  --serve PORT: watch it at http://127.0.0.1:PORT/ (the champion replayed in 3-D)\n"
        "  mpirun -n N neatpilot train ... --mpi: the same run, its episodes on N processes",
        desc);
    return 0;
  }
  requireGiven(vm, "seed", seed >= 0, "0 or more");
  requireGiven(vm, "threads", threads >= 1 && threads <= kMaxThreads, "1 .. 1024");
  requireGiven(vm, "generations", generations >= 1, "at least 1");
  requireGiven(vm, "serve", serve >= 0 && serve <= 65535, "0 .. 65535");
  requireGiven(vm, "mpi-deadline", mpi_deadline_s > 0, "above 0");
  checkReportOptions(vm, report_sources);
  if (serve < 0 && (vm.count("telemetry") || vm.count("title"))) {
    throw host::UsageError("--telemetry and --title belong to --serve");
  }
  if (out.empty() == resume.empty()) {
    throw host::UsageError("give either --out DIR (a new run) or --resume DIR");
  }
  if (!out.empty() && std::filesystem::exists(out) && !std::filesystem::is_directory(out)) {
    throw host::UsageError("--out " + out + " is a file; a run needs a directory of its own");
  }
  host::TrainOptions o;
  host::Config config;
  if (!resume.empty()) {
    if (!common.config_files.empty() || !common.overrides.empty() || seed >= 0 || !fc.empty()) {
      throw host::UsageError("a resumed run keeps its own " + resume +
                             "/config.ini: drop --config, --set, --seed and --fc");
    }
    setUp(common);
    o.out_dir = resume;
    o.resume = true;
  } else {
    config = setUp(common);
    if (seed >= 0) config.set("train.seed", std::to_string(seed), "--seed");
    if (!fc.empty()) config.set("train.fc", fc, "--fc");
    // recorded in the run's config.ini, so that a resumed run ends where this one would
    if (generations > 0) {
      config.set("train.generations", std::to_string(generations), "--generations");
      generations = 0;
    }
    o.out_dir = out;
  }
  const unsigned cores = std::thread::hardware_concurrency();
  o.threads = threads > 0 ? threads : static_cast<int>(cores > 0 ? cores : 1);
  o.generations = generations;
  o.stop = &interruptFlag();
  const bool json = common.json;
  o.on_generation = [json](const host::GenerationReport& r) {
    const auto& s = r.stats;
    if (json) return;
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
  };
  const auto run_config = o.resume ? host::runConfig(o.out_dir) : config;
  if (mpi) {
    // every rank reads the same arguments, so each refuses this alike before MPI starts
    const auto fc_name = run_config.getString("train.fc");
    if (fc_name != "loopback") {
      throw host::UsageError("--mpi flies its episodes on the loopback; train.fc is " + fc_name);
    }
  }
#ifdef NEATPILOT_HAVE_MPI
  std::unique_ptr<npmpi::MpiSession> session;
  if (mpi) {
    session = std::make_unique<npmpi::MpiSession>(argc, argv);
    // the other ranks only fly: the configuration comes from rank 0 with the first message
    if (session->rank() > 0) return npmpi::runWorker(*session, o.threads, o.stop);
    o.make_farm = [mpi_deadline_s, s = session.get()](host::EvaluatorPool& pool,
                                                      const std::string& ini) {
      return std::make_unique<npmpi::MpiFarm>(*s, pool, ini, npmpi::MpiFarmOptions{mpi_deadline_s});
    };
  }
#else
  if (mpi) {
    throw host::UsageError(
        "this neatpilot was built without MPI: install libopenmpi-dev (bash .ci/install-deps) "
        "and build again");
  }
#endif
  const auto fcs = host::parseFcList(run_config.getString("train.fc"));
  if (fcs.front().kind != host::FcAddress::Kind::Loopback) {
    spdlog::info("train: {} on a bench of {} FC{}, one episode on each at a time{}", o.out_dir,
                 fcs.size(), fcs.size() == 1 ? "" : "s", o.resume ? " (resuming)" : "");
  } else {
    spdlog::info("train: {} with {} threads{}", o.out_dir, o.threads,
                 o.resume ? " (resuming)" : "");
  }
  std::unique_ptr<LiveReport> live;
  if (serve >= 0) {
    report::LiveServerOptions live_options;
    live_options.port = serve;
    live_options.sources = report_sources;
    live_options.sources.run_dirs = {o.out_dir};
    live = std::make_unique<LiveReport>(live_options, o.stop);
  }
#ifdef NEATPILOT_HAVE_MPI
  host::TrainResult r;
  try {
    r = host::train(config, o);
  } catch (const std::exception& e) {
    // the worker ranks wait for rank 0: without it they would wait for ever
    if (!session) throw;
    std::cerr << "neatpilot train: " << e.what() << std::endl;
    npmpi::MpiSession::abortAll(1);
  }
#else
  const auto r = host::train(config, o);
#endif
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
  } else {
    std::cout << (r.interrupted ? "interrupted" : "done") << " after " << r.generations_done
              << " generations, " << r.evaluations << " episodes, " << minutesSeconds(r.wall_s)
              << " wall\n"
              << (r.champion_generation < 1
                      ? std::string("champion   none yet (no generation had ended)")
                      : "champion   fitness " + shortest(r.champion_fitness) + " (generation " +
                            std::to_string(r.champion_generation) + ")")
              << (r.interrupted || r.champion_generation < 1 ? ""
                  : r.champion_breakdown.succeeded           ? ", succeeds in its replay"
                                                             : ", fails in its replay")
              << "\n"
              << "run        " << o.out_dir << (r.interrupted ? " (continue with --resume)" : "")
              << "\n";
  }
  return r.interrupted ? 130 : 0;
}

}  // namespace cli
