// Training on a bench of several FCs: `neatpilot vfc` devices on their own pseudo-terminals,
// one episode on each at a time. In lockstep the bench run equals the loopback run byte for
// byte; in real time both devices are kept busy; a hybrid run re-flies its best genomes on the
// bench and logs both fitness values side by side.
#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "run_process.hpp"
#include "vfc_device.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

fs::path scratch(const std::string& name) {
  const auto d =
      fs::temp_directory_path() / ("np_bench_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string fileText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// what every process of a test runs with: the virtual FCs must be tuned as the run's loopback
std::vector<std::string> configArgs() {
  return {"--config", std::string(NEATPILOT_SOURCE_DIR) + "/configs/experiments/quick_hover.ini",
          "--set", "scenario.duration_s=3"};
}

// a virtual FC in its own process on a fresh pty, tuned as the runs are (and then `retune`)
nptest::VfcDevice startVfc(const fs::path& dir, const std::string& log, bool lockstep,
                           const std::vector<std::string>& retune = {}) {
  std::vector<std::string> argv = {NEATPILOT_EXE, "vfc", "--pty"};
  if (lockstep) argv.push_back("--lockstep");
  for (const auto& a : configArgs()) argv.push_back(a);
  argv.insert(argv.end(), retune.begin(), retune.end());
  return nptest::VfcDevice(argv, dir.string(), (dir / log).string());
}

std::vector<std::string> trainArgs(const fs::path& out, std::vector<std::string> extra) {
  std::vector<std::string> v = {NEATPILOT_EXE, "train"};
  for (const auto& a : configArgs()) v.push_back(a);
  for (const auto& a : {"--set", "neat.population_size=8", "--set", "train.trials=2", "--set",
                        "train.validation_episodes=2", "--set", "hitl.lockstep=true",
                        "--generations", "2", "--seed", "4", "--out"}) {
    v.emplace_back(a);
  }
  v.push_back(out.string());
  v.insert(v.end(), extra.begin(), extra.end());
  return v;
}

void expectSameFiles(const fs::path& a, const fs::path& b) {
  for (const char* f :
       {"generations.csv", "champion.json", "champion_telemetry.csv", "validation_seeds.csv"}) {
    ASSERT_TRUE(fs::exists(a / f)) << a / f;
    EXPECT_EQ(fileText(a / f), fileText(b / f)) << f << " differs between " << a << " and " << b;
  }
}

std::vector<std::vector<std::string>> csvRows(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST(TrainBench, TwoLockstepDevicesGiveTheLoopbackRunAndAreBothKeptBusy) {
  const auto dir = scratch("lockstep");
  auto a = startVfc(dir, "a.log", true), b = startVfc(dir, "b.log", true);
  ASSERT_FALSE(a.path().empty() || b.path().empty()) << "a vfc printed no pty path";

  const auto bench =
      nptest::runProcess(trainArgs(dir / "bench", {"--fc", a.fc() + "," + b.fc(), "--json"}), 300);
  ASSERT_EQ(bench.exit_code, 0) << bench.err;
  EXPECT_NE(bench.err.find("a bench of 2 FCs"), std::string::npos) << bench.err;
  const auto loop = nptest::runProcess(trainArgs(dir / "loop", {"--threads", "1"}), 300);
  ASSERT_EQ(loop.exit_code, 0) << loop.err;
  expectSameFiles(dir / "bench", dir / "loop");

  // 8 genomes x 2 episodes + 2 x 5 validation a generation, and the replay: each device flew a
  // good share of them (every episode is at least a second of 1 kHz frames before it can crash)
  const long frames_a = a.stopAndCountFrames(), frames_b = b.stopAndCountFrames();
  EXPECT_GT(frames_a, 10 * 1000) << "device a was left idle";
  EXPECT_GT(frames_b, 10 * 1000) << "device b was left idle";
  fs::remove_all(dir);
}

TEST(TrainBench, HybridRunReflightsLogBothFitnessesAndLeaveTrainingAsItWas) {
  const auto dir = scratch("hybrid");
  auto a = startVfc(dir, "a.log", true), b = startVfc(dir, "b.log", true);
  ASSERT_FALSE(a.path().empty() || b.path().empty()) << "a vfc printed no pty path";
  const auto hybrid = nptest::runProcess(
      trainArgs(dir / "hybrid", {"--set", "train.reflight_fc=" + a.fc() + "," + b.fc(), "--set",
                                 "train.reflight_top=3", "--threads", "2"}),
      300);
  ASSERT_EQ(hybrid.exit_code, 0) << hybrid.err;
  EXPECT_NE(hybrid.err.find("re-flown on the bench"), std::string::npos) << hybrid.err;
  const auto plain = nptest::runProcess(trainArgs(dir / "plain", {"--threads", "2"}), 300);
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  expectSameFiles(dir / "hybrid", dir / "plain");
  EXPECT_FALSE(fs::exists(dir / "plain" / "reflights.csv"));

  const auto rows = csvRows(dir / "hybrid" / "reflights.csv");
  ASSERT_EQ(rows.size(), 1u + 2 * 3) << "a header and 3 genomes for each of 2 generations";
  EXPECT_EQ(rows[0][0], "generation");
  ASSERT_EQ(rows[0].size(), 10u);
  EXPECT_EQ(rows[0][9], "bench_fcs");
  EXPECT_EQ(rows[0][3], "loopback_fitness");
  EXPECT_EQ(rows[0][4], "bench_fitness");
  const auto generations = csvRows(dir / "plain" / "generations.csv");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& r = rows[i];
    EXPECT_EQ(r[0], std::to_string((i - 1) / 3 + 1));
    EXPECT_EQ(r[1], std::to_string((i - 1) % 3 + 1));
    EXPECT_EQ(r[6], "2") << "each genome re-flies its generation's 2 training episodes";
    // which FC of the two flew each of them
    ASSERT_EQ(r.size(), 10u);
    ASSERT_EQ(r[9].size(), 3u) << r[9];
    for (const char fc : {r[9][0], r[9][2]}) EXPECT_TRUE(fc == '1' || fc == '2') << r[9];
    // the lockstep virtual FC over a pty is the loopback's FC: the gap is nothing
    EXPECT_EQ(r[3], r[4]) << "row " << i;
    EXPECT_EQ(r[5], "0.000000") << "row " << i;
    if (r[1] == "1") {
      EXPECT_EQ(r[3], generations[std::stoul(r[0])][1]) << "rank 1 is the best";
    }
  }

  // resumed for a third generation: the first two generations' rows stay, once each
  auto more = nptest::runProcess(
      {NEATPILOT_EXE, "train", "--resume", (dir / "hybrid").string(), "--generations", "3"}, 300);
  ASSERT_EQ(more.exit_code, 0) << more.err;
  const auto resumed = csvRows(dir / "hybrid" / "reflights.csv");
  ASSERT_EQ(resumed.size(), 1u + 3 * 3);
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(resumed[i], rows[i]) << "row " << i;
  EXPECT_EQ(resumed.back()[0], "3");
  EXPECT_GT(a.stopAndCountFrames(), 1000);
  EXPECT_GT(b.stopAndCountFrames(), 1000);
  fs::remove_all(dir);
}

// train.crown = reflight: the champion is the re-flown genome that did best on the bench. The
// device here is another FC than the loopback (angle mode without stick feedforward), so the
// two fitness values part; the champion is the best bench row of all generations, and its bench
// fitness is kept in the checkpoint for a resumed run to beat
TEST(TrainBench, AHybridRunCanCrownByTheReflights) {
  const auto dir = scratch("crown");
  auto a = startVfc(dir, "a.log", true, {"--set", "fc.level_f=0"});
  ASSERT_FALSE(a.path().empty()) << "the vfc printed no pty path";
  const auto run = nptest::runProcess(
      trainArgs(dir / "run", {"--set", "train.reflight_fc=" + a.fc(), "--set",
                              "train.reflight_top=4", "--set", "train.crown=reflight"}),
      300);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto rows = csvRows(dir / "run" / "reflights.csv");
  ASSERT_EQ(rows.size(), 1u + 2 * 4);
  std::size_t best = 1;
  bool parted = false;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (std::stod(rows[i][4]) > std::stod(rows[best][4])) best = i;
    parted = parted || rows[i][3] != rows[i][4];
  }
  EXPECT_TRUE(parted) << "the device flew as the loopback: the test shows nothing";
  const auto champion = nlohmann::json::parse(fileText(dir / "run" / "champion.json"));
  EXPECT_EQ(std::to_string(champion["genome"]["id"].get<long long>()), rows[best][2]);
  // crowned as a plain run is (by validation), the same run has another champion here
  const auto plain = nptest::runProcess(
      trainArgs(dir / "plain",
                {"--set", "train.reflight_fc=" + a.fc(), "--set", "train.reflight_top=4"}),
      300);
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_NE(nlohmann::json::parse(fileText(dir / "plain" / "champion.json"))["genome"]["id"],
            champion["genome"]["id"]);
  const auto checkpoint = nlohmann::json::parse(fileText(dir / "run" / "checkpoint.json"));
  EXPECT_NEAR(checkpoint["champion"]["reflight_fitness"].get<double>(), std::stod(rows[best][4]),
              1e-5);

  const auto refused =
      nptest::runProcess(trainArgs(dir / "refused", {"--set", "train.crown=reflight"}), 60);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("train.reflight_fc"), std::string::npos) << refused.err;
  fs::remove_all(dir);
}

// A lockstep device that a loaded machine does not schedule for a while answers late; it must
// not be asked twice (a resent MSP_SIMULATOR runs its FC loop twice and forks the flight from
// the loopback's). Here the device is paused for 600 ms again and again, far past one reply's
// 250 ms, while the best genomes re-fly on it: every re-flight still scores as on the loopback.
TEST(TrainBench, ALockstepDeviceThatStallsStillScoresAsTheLoopback) {
  const auto dir = scratch("stall");
  auto a = startVfc(dir, "a.log", true);
  ASSERT_FALSE(a.path().empty()) << "the vfc printed no pty path";
  std::atomic<bool> done{false};
  std::thread staller([&] {
    while (!done) {
      std::this_thread::sleep_for(300ms);
      a.process().signal(SIGSTOP);
      std::this_thread::sleep_for(600ms);
      a.process().signal(SIGCONT);
    }
  });
  const auto hybrid =
      nptest::runProcess(trainArgs(dir / "hybrid", {"--set", "train.reflight_fc=" + a.fc(), "--set",
                                                    "train.reflight_top=2", "--threads", "2"}),
                         600);
  done = true;
  staller.join();
  a.process().signal(SIGCONT);
  ASSERT_EQ(hybrid.exit_code, 0) << hybrid.err;
  const auto rows = csvRows(dir / "hybrid" / "reflights.csv");
  ASSERT_EQ(rows.size(), 1u + 2 * 2) << "a header and 2 genomes for each of 2 generations";
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), 10u);
    EXPECT_EQ(rows[i][3], rows[i][4]) << "row " << i << ": the device flew another flight";
  }
  EXPECT_GT(a.stopAndCountFrames(), 1000);
  fs::remove_all(dir);
}

// In real time the pty path promises what a USB bench does: every FC flies, the run ends, the
// re-flights are logged. The fitness there depends on the machine's load.
TEST(TrainBench, RealTimeDevicesBothFlyTheReflights) {
  const auto dir = scratch("realtime");
  auto a = startVfc(dir, "a.log", false), b = startVfc(dir, "b.log", false);
  ASSERT_FALSE(a.path().empty() || b.path().empty()) << "a vfc printed no pty path";
  auto args =
      trainArgs(dir / "run", {"--set", "train.reflight_fc=" + a.fc() + "," + b.fc(), "--set",
                              "train.reflight_top=2", "--set", "train.reflight_every=2", "--set",
                              "hitl.lockstep=false", "--threads", "2"});
  const auto run = nptest::runProcess(args, 300);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto rows = csvRows(dir / "run" / "reflights.csv");
  ASSERT_EQ(rows.size(), 1u + 2) << "every second generation: the 2nd alone";
  std::string flown_on;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i][0], "2");
    EXPECT_EQ(rows[i][6], "2");
    ASSERT_EQ(rows[i].size(), 10u);
    flown_on += rows[i][9] + " ";
  }
  // four episodes of at least a second each in real time: both FCs took some
  EXPECT_NE(flown_on.find('1'), std::string::npos) << flown_on;
  EXPECT_NE(flown_on.find('2'), std::string::npos) << flown_on;
  EXPECT_GT(a.stopAndCountFrames(), 50) << "device a flew nothing";
  EXPECT_GT(b.stopAndCountFrames(), 50) << "device b flew nothing";
  fs::remove_all(dir);
}

TEST(TrainBench, RefusesABenchItCannotFlyBeforeAnythingFlies) {
  const auto dir = scratch("refusals");
  const auto twice = nptest::runProcess(
      trainArgs(dir / "twice", {"--fc", "serial:/dev/ttyS0,serial:/dev/ttyS0"}), 60);
  EXPECT_EQ(twice.exit_code, 2) << twice.err;
  EXPECT_NE(twice.err.find("listed twice"), std::string::npos) << twice.err;
  EXPECT_FALSE(fs::exists(dir / "twice" / "generations.csv"));
  const auto bench_hybrid = nptest::runProcess(
      trainArgs(dir / "bh",
                {"--fc", "serial:/dev/ttyS0", "--set", "train.reflight_fc=serial:/dev/ttyS1"}),
      60);
  EXPECT_NE(bench_hybrid.exit_code, 0);
  EXPECT_NE(bench_hybrid.err.find("already a bench"), std::string::npos) << bench_hybrid.err;
  fs::remove_all(dir);
}

// Betaflight SITL's UDP and TCP ports are fixed in its source, so two instances need two
// network namespaces: each here gets its own, joined to this one by a veth pair, and neatpilot
// reaches them as betaflight-sitl:ADDRESS. Needs NEATPILOT_BETAFLIGHT_SITL and root (ip netns).
class TwoBetaflightSitls : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* bin = std::getenv("NEATPILOT_BETAFLIGHT_SITL");
    if (!bin || !*bin) {
      GTEST_SKIP() << "set NEATPILOT_BETAFLIGHT_SITL=/path/to/betaflight_SITL to run";
    }
    ASSERT_TRUE(fs::exists(bin)) << bin;
    dir_ = scratch("bf_sitls");
    const std::string tag = std::to_string(::getpid() % 100000);
    for (int k = 1; k <= 2; ++k) {
      const std::string ns = "npbf" + tag + "n" + std::to_string(k);
      const std::string outside = "npbf" + tag + "h" + std::to_string(k);
      const std::string inside = "npbf" + tag + "s" + std::to_string(k);
      const std::string subnet = "10.213." + std::to_string(k) + ".";
      if (nptest::runProcess({kIp, "netns", "add", ns}, 10).exit_code != 0) {
        GTEST_SKIP() << "cannot create a network namespace (needs root and iproute2): each "
                        "Betaflight SITL needs its own, as its ports are fixed";
      }
      namespaces_.push_back(ns);
      links_.push_back(outside);
      const std::vector<std::vector<std::string>> steps = {
          {kIp, "link", "add", outside, "type", "veth", "peer", "name", inside},
          {kIp, "link", "set", inside, "netns", ns},
          {kIp, "addr", "add", subnet + "1/24", "dev", outside},
          {kIp, "link", "set", outside, "up"},
          {kIp, "netns", "exec", ns, kIp, "addr", "add", subnet + "2/24", "dev", inside},
          {kIp, "netns", "exec", ns, kIp, "link", "set", inside, "up"},
          {kIp, "netns", "exec", ns, kIp, "link", "set", "lo", "up"}};
      for (const auto& step : steps) {
        const auto r = nptest::runProcess(step, 10);
        ASSERT_EQ(r.exit_code, 0) << step[1] << " " << step[2] << ": " << r.err;
      }
      const auto home = dir_ / ("sitl" + std::to_string(k));  // its eeprom.bin
      fs::create_directories(home);
      logs_.push_back(home / "sitl.log");
      sitls_.push_back(std::make_unique<nptest::BackgroundProcess>(
          std::vector<std::string>{kIp, "netns", "exec", ns, bin, "--ip", subnet + "1"},
          home.string(), logs_.back().string()));
      fcs_ += (fcs_.empty() ? "" : ",") + ("betaflight-sitl:" + subnet + "2");
    }
  }
  void TearDown() override {
    sitls_.clear();
    // the pair's end here first: a namespace's deletion frees its links only some time later
    for (const auto& link : links_) nptest::runProcess({kIp, "link", "del", link}, 10);
    for (const auto& ns : namespaces_) nptest::runProcess({kIp, "netns", "del", ns}, 10);
    if (!dir_.empty()) fs::remove_all(dir_);
  }

  static constexpr const char* kIp = "/usr/sbin/ip";
  fs::path dir_;
  std::vector<std::string> namespaces_, links_;
  std::vector<fs::path> logs_;
  std::vector<std::unique_ptr<nptest::BackgroundProcess>> sitls_;
  std::string fcs_;
};

TEST_F(TwoBetaflightSitls, TrainOnBothAtOnce) {
  const auto run = nptest::runProcess(
      {NEATPILOT_EXE, "train", "--config",
       std::string(NEATPILOT_SOURCE_DIR) + "/configs/experiments/quick_hover.ini", "--set",
       "scenario.duration_s=3", "--set", "neat.population_size=4", "--generations", "2", "--seed",
       "4", "--fc", fcs_, "--out", (dir_ / "run").string()},
      300);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("a bench of 2 FCs"), std::string::npos) << run.err;
  EXPECT_EQ(csvRows(dir_ / "run" / "generations.csv").size(), 3u);
  // each episode opens a new MSP connection: 8 episodes and the replay on the two
  for (const auto& log : logs_) {
    const std::string text = fileText(log);
    std::size_t connections = 0;
    for (auto at = text.find("New connection"); at != std::string::npos;
         at = text.find("New connection", at + 1)) {
      ++connections;
    }
    EXPECT_GE(connections, 2u) << log << " flew too little of the run";
  }
}

}  // namespace
