// `train --mpi` under mpirun on this machine: any number of ranks and threads gives the
// single-process run byte for byte, and a worker rank killed mid-run is survived with the same
// result; and the Slurm job script on a one-node cluster gives it too. Skipped where neatpilot
// was built without MPI or mpirun (or Slurm, for its test) is missing.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "one_node_slurm.hpp"
#include "run_process.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const char* kMpirun = "/usr/bin/mpirun";

std::string fileText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path freshDir(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("np_mpi_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

// a run small enough for a test, with trials and validation so that both batch kinds cross,
// staged trials (a second batch of training jobs) and short episodes early (jobs that carry
// their length)
std::vector<std::string> trainOptions(const fs::path& out, int generations) {
  return {
      "--config",      std::string(NEATPILOT_SOURCE_DIR) + "/configs/experiments/quick_hover.ini",
      "--set",         "neat.population_size=16",
      "--set",         "scenario.duration_s=8",
      "--set",         "train.trials=2",
      "--set",         "train.validation_episodes=3",
      "--set",         "train.staged_keep=0.5",
      "--set",         "train.short_episode_s=4",
      "--set",         "train.short_generations=2",
      "--generations", std::to_string(generations),
      "--seed",        "4",
      "--out",         out.string()};
}

std::vector<std::string> trainArgs(const fs::path& out, int generations, int threads) {
  std::vector<std::string> v{NEATPILOT_EXE, "train"};
  const auto options = trainOptions(out, generations);
  v.insert(v.end(), options.begin(), options.end());
  v.insert(v.end(), {"--threads", std::to_string(threads)});
  return v;
}

std::vector<std::string> underMpirun(int ranks, std::vector<std::string> args,
                                     std::vector<std::string> mpirun_options = {}) {
  std::vector<std::string> v = {kMpirun, "--oversubscribe", "-n", std::to_string(ranks)};
  v.insert(v.end(), mpirun_options.begin(), mpirun_options.end());
  v.insert(v.end(), args.begin(), args.end());
  v.push_back("--mpi");
  return v;
}

class MpiTrain : public ::testing::Test {
 protected:
  void SetUp() override {
#ifndef NEATPILOT_HAVE_MPI
    GTEST_SKIP() << "neatpilot was built without MPI (libopenmpi-dev not installed)";
#endif
    if (!fs::exists(kMpirun)) GTEST_SKIP() << "no " << kMpirun << " (Debian's openmpi-bin)";
    // Open MPI refuses root unless told; CI runs as root
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    // in the sanitizer build the ranks keep ASan and UBSan but not leak checking: Open MPI's
    // components leave allocations at exit from code it has unloaded, which LeakSanitizer can
    // neither name nor suppress
    const char* asan = std::getenv("ASAN_OPTIONS");
    const std::string options = asan && *asan ? std::string(asan) + ":" : std::string();
    ::setenv("ASAN_OPTIONS", (options + "detect_leaks=0").c_str(), 1);
  }

  void expectSameRun(const fs::path& a, const fs::path& b) {
    for (const char* f : {"generations.csv", "champion.json", "champion_telemetry.csv",
                          "champion.bbl", "validation_seeds.csv"}) {
      EXPECT_EQ(fileText(a / f), fileText(b / f)) << f << " differs between " << a << " and " << b;
    }
    EXPECT_FALSE(fileText(a / "generations.csv").empty());
  }
};

TEST_F(MpiTrain, TwoAndThreeRanksGiveTheSingleProcessRun) {
  const auto single = freshDir("single"), two = freshDir("two"), three = freshDir("three");
  auto r = nptest::runProcess(trainArgs(single, 5, 1), 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = nptest::runProcess(underMpirun(2, trainArgs(two, 5, 1)), 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("mpi: 2 processes"), std::string::npos) << r.err;
  r = nptest::runProcess(underMpirun(3, trainArgs(three, 5, 2)), 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expectSameRun(single, two);
  expectSameRun(single, three);
  // only rank 0 writes a run directory: the workers leave nothing behind
  EXPECT_TRUE(fs::exists(three / "checkpoint.json"));
  for (const auto& d : {single, two, three}) fs::remove_all(d);
}

// the process of `rank` among those running with `marker` on their command line
int pidOfRank(int rank, const std::string& marker) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const auto name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const auto cmdline = fileText(e.path() / "cmdline");
    if (cmdline.find(marker) == std::string::npos || cmdline.rfind("/usr/bin/mpirun", 0) == 0) {
      continue;
    }
    const auto environ = fileText(e.path() / "environ");
    if (environ.find("OMPI_COMM_WORLD_RANK=" + std::to_string(rank) + '\0') != std::string::npos) {
      return std::stoi(name);
    }
  }
  return -1;
}

int generationsWritten(const fs::path& run) {
  std::ifstream in(run / "generations.csv");
  int lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  return lines - 1;
}

// once `run` has written `generations` generations, SIGKILL its rank `rank`
void killRankAfter(const fs::path& run, int generations, int rank, const fs::path& log) {
  for (int i = 0; i < 1200 && generationsWritten(run) < generations; ++i)
    std::this_thread::sleep_for(50ms);
  ASSERT_GE(generationsWritten(run), generations) << fileText(log);
  const int pid = pidOfRank(rank, run.string());
  ASSERT_GT(pid, 0) << "rank " << rank << " not found";
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
}

TEST_F(MpiTrain, AKilledWorkerIsSurvivedWithTheSameResult) {
  const auto single = freshDir("ref"), survived = freshDir("survived");
  auto r = nptest::runProcess(trainArgs(single, 12, 1), 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto log = fs::temp_directory_path() / ("np_mpi_kill_" + std::to_string(::getpid()));
  auto args = trainArgs(survived, 12, 1);
  args.insert(args.end(), {"--mpi-deadline", "2"});  // the dead rank is given up on soon
  {
    // --enable-recovery: Open MPI keeps the other ranks when one dies
    nptest::BackgroundProcess run(underMpirun(3, args, {"--enable-recovery"}),
                                  fs::temp_directory_path().string(), log.string());
    killRankAfter(survived, 2, 1, log);
    if (HasFatalFailure()) return;
    EXPECT_EQ(run.waitExit(300), 0) << fileText(log);
  }
  EXPECT_NE(fileText(log).find("rank 1 has not answered"), std::string::npos) << fileText(log);
  expectSameRun(single, survived);
  fs::remove_all(single);
  fs::remove_all(survived);
  fs::remove(log);
}

// rank 0 killed: the job ends, and the run resumes from its last checkpoint to the same result
TEST_F(MpiTrain, AKilledRankZeroLeavesACheckpointToResumeFrom) {
  const auto single = freshDir("ref0"), resumed = freshDir("resumed");
  auto r = nptest::runProcess(trainArgs(single, 12, 1), 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto log = fs::temp_directory_path() / ("np_mpi_kill0_" + std::to_string(::getpid()));
  {
    nptest::BackgroundProcess run(underMpirun(2, trainArgs(resumed, 12, 1)),
                                  fs::temp_directory_path().string(), log.string());
    killRankAfter(resumed, 3, 0, log);
    if (HasFatalFailure()) return;
    EXPECT_NE(run.waitExit(60), 0) << "mpirun ends the job when rank 0 dies";
  }
  ASSERT_LT(generationsWritten(resumed), 12) << "rank 0 was killed after the run had ended";
  auto more =
      underMpirun(2, {NEATPILOT_EXE, "train", "--resume", resumed.string(), "--threads", "1"});
  r = nptest::runProcess(more, 300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expectSameRun(single, resumed);
  fs::remove_all(single);
  fs::remove_all(resumed);
  fs::remove(log);
}

// `bench --only mpi`: the same short run under 1 and 2 processes, each timed and compared
TEST_F(MpiTrain, BenchTimesTheSameRunForEachProcessCount) {
  const auto r = nptest::runProcess(
      {NEATPILOT_EXE, "bench", "--quick", "--only", "mpi", "--mpi-ranks", "1,2", "--config",
       std::string(NEATPILOT_SOURCE_DIR) + "/configs/experiments/quick_hover.ini", "--set",
       "neat.population_size=8", "--set", "scenario.duration_s=4", "--log-level", "warn"},
      300);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("mpi_runs")) << r.out;
  const auto& runs = j["mpi_runs"];
  ASSERT_EQ(runs.size(), 2u) << "one quick round of 1 and 2 processes";
  EXPECT_EQ(runs[0]["ranks"], 1);
  EXPECT_EQ(runs[1]["ranks"], 2);
  // the same run whatever the count: the same episodes flown
  EXPECT_EQ(runs[0]["episodes"], runs[1]["episodes"]);
  EXPECT_GT(runs[0]["episodes"].get<double>(), 0);
  for (const auto& run : runs) EXPECT_GT(run["episodes_per_s"].get<double>(), 0);
  EXPECT_DOUBLE_EQ(j["mpi_efficiency_1_ranks"].get<double>(), 1.0);
  const double rate1 = j["mpi_episodes_per_s_1_ranks"], rate2 = j["mpi_episodes_per_s_2_ranks"];
  EXPECT_NEAR(j["mpi_efficiency_2_ranks"].get<double>(), rate2 / (2 * rate1), 1e-9);
}

// An mpirun that fails (here one that refuses, as Open MPI refuses root) costs the MPI figures
// only: what the bench measured before is printed, with the reason, and the run fails.
TEST_F(MpiTrain, AFailingMpirunKeepsTheOtherFiguresAndFailsTheRun) {
  const auto dir = fs::temp_directory_path() / ("np_mpi_refuses_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::ofstream script(dir / "mpirun");
    script << "#!/bin/sh\necho 'mpirun has detected an attempt to run as root.' >&2\nexit 1\n";
  }
  fs::permissions(dir / "mpirun", fs::perms::owner_all);
  const std::string path = "PATH=" + dir.string() + ":" + std::getenv("PATH");
  const auto r = nptest::runProcess(
      {"/usr/bin/env", path, NEATPILOT_EXE, "bench", "--quick", "--only", "msp,mpi", "--set",
       "bench.msp_frames=20000", "--mpi-ranks", "1,2", "--log-level", "warn"},
      120);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["msp_decode_ns"].get<double>(), 0.0) << "the MSP figures were lost";
  ASSERT_TRUE(j.contains("mpi_failed")) << r.out;
  EXPECT_NE(j["mpi_failed"].get<std::string>().find("run as root"), std::string::npos);
  EXPECT_FALSE(j.contains("mpi_runs"));
  EXPECT_NE(r.err.find("mpirun -n 1 failed"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace

namespace {

// configs/slurm/train.sbatch, the script docs/mpi-and-benches.md gives, submitted as it is to a
// one-node Slurm with two tasks of one core: its srun line starts two neatpilot processes that
// join through PMIx, and the run directory is the single-process run's
class SlurmTrain : public MpiTrain {
 protected:
  void runTheJobScript(const fs::path& base) {
    const nptest::OneNodeSlurm cluster(base / "cluster");
    const auto single = base / "single", under_slurm = base / "under_slurm";
    auto r = nptest::runProcess(trainArgs(single, 5, 1), 300);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // the script calls neatpilot by name, as on a cluster where it is installed
    const char* path = std::getenv("PATH");
    const std::string old_path = path ? path : "";
    ::setenv("PATH", (fs::path(NEATPILOT_EXE).parent_path().string() + ":" + old_path).c_str(), 1);
    const auto log = base / "job.log";
    std::vector<std::string> sbatch{
        "/usr/bin/sbatch",
        "--wait",
        "--nodes=1",
        "--ntasks=2",
        "--ntasks-per-node=2",
        "--cpus-per-task=1",
        "--overcommit",
        "--time=00:10:00",
        "--chdir=" + base.string(),
        "--output=" + log.string(),
        std::string(NEATPILOT_SOURCE_DIR) + "/configs/slurm/train.sbatch"};
    const auto options = trainOptions(under_slurm, 5);
    sbatch.insert(sbatch.end(), options.begin(), options.end());
    r = nptest::runProcess(sbatch, 300);
    ::setenv("PATH", old_path.c_str(), 1);
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err << fileText(log);
    EXPECT_NE(fileText(log).find("mpi: 2 processes"), std::string::npos) << fileText(log);
    expectSameRun(single, under_slurm);
  }
};

TEST_F(SlurmTrain, TheJobScriptGivesTheSingleProcessRun) {
  const auto why = nptest::OneNodeSlurm::whyNot();
  if (!why.empty()) GTEST_SKIP() << why;
  const auto base = freshDir("slurm");
  runTheJobScript(base);
  fs::remove_all(base);
}

}  // namespace
