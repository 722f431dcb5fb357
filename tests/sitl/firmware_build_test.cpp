// `neatpilot firmware build` on real checkouts: the patched SITL builds, flies with AUX2 high
// (fly --pilot firmware) and the network inside the firmware computes, step for step, what the
// host build of the same C computes on the inputs the firmware gave it. Runs when
// NEATPILOT_BETAFLIGHT_TREE / NEATPILOT_INAV_TREE name clean checkouts (Betaflight master with
// its submodules, INAV 9.x; INAV needs ruby), skips otherwise. The tree is patched, built and
// reverted: it must be clean before and is checked clean after.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "neatpilot/fwexport/host_build.hpp"
#include "run_process.hpp"

namespace {

namespace fs = std::filesystem;

struct LoggedStep {
  std::vector<std::int16_t> in;
  std::array<std::int16_t, 4> rc{};
};

// the glue's log: step number, the inputs, then throttle, yaw, pitch and roll
std::vector<LoggedStep> readNetLog(const fs::path& path, int inputs) {
  std::vector<LoggedStep> steps;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    std::istringstream row(line);
    long step = 0;
    LoggedStep s;
    s.in.resize(static_cast<std::size_t>(inputs));
    row >> step;
    for (auto& v : s.in) row >> v;
    for (auto& v : s.rc) row >> v;
    if (row) steps.push_back(s);
  }
  return steps;
}

// the host build of the same np_net.c over the firmware's inputs, from reset
int mismatches(const std::string& export_dir, const std::vector<LoggedStep>& steps) {
  auto build = fwexport::HostBuild::compile(export_dir, "np");
  build.reset();
  int bad = 0;
  for (const auto& s : steps) {
    std::array<std::int16_t, 4> rc{};
    build.step(s.in, rc);
    if (rc != s.rc) ++bad;
  }
  return bad;
}

std::string gitStatus(const std::string& tree) {
  return nptest::runProcess({"git", "-C", tree, "status", "--porcelain"}).out;
}

class FirmwareBuild : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("neatpilot_fwbuild_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    sitl_.reset();
    ::unsetenv("NEATPILOT_NET_LOG");
    fs::remove_all(dir_);
  }

  // export, patch and build SITL, keep the image, revert: the tree ends as it began
  std::string buildSitl(const std::string& tree, const char* firmware, const char* genome,
                        const std::string& config, const char* image) {
    const std::string exported = (dir_ / "export").string();
    std::vector<std::string> argv{
        NEATPILOT_EXE, "export", std::string(NEATPILOT_TESTDATA_DIR) + "/genomes/" + genome,
        "--out",       exported, "--no-cortex-m"};
    if (!config.empty()) argv.insert(argv.end(), {"--config", config});
    auto r = nptest::runProcess(argv, 300);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const std::string out = (dir_ / "build").string();
    r = nptest::runProcess(
        {NEATPILOT_EXE, "firmware", "build", "--tree", tree, "--firmware", firmware, "--target",
         "SITL", "--pilot", "exported:" + exported, "--out", out, "--no-baseline", "--json"},
        1800);
    const auto revert = nptest::runProcess(
        {NEATPILOT_EXE, "firmware", "revert", "--tree", tree, "--firmware", firmware});
    EXPECT_EQ(revert.exit_code, 0) << revert.err;
    EXPECT_EQ(gitStatus(tree), "") << "the tree is not clean after revert";
    EXPECT_EQ(r.exit_code, 0) << r.err << r.out.substr(0, 2000);
    // --json prints the report alone; sizes.json holds the same
    const auto printed = nlohmann::json::parse(r.out, nullptr, false);
    EXPECT_FALSE(printed.is_discarded()) << r.out.substr(0, 500);
    std::ifstream sizes_file(fs::path(out) / "sizes.json");
    const auto sizes = nlohmann::json::parse(sizes_file, nullptr, false);
    EXPECT_FALSE(sizes.is_discarded());
    EXPECT_GT(sizes["patched"]["flash"].get<long>(), 100000);
    if (!printed.is_discarded()) {
      EXPECT_EQ(printed, sizes);
    }
    // the patch names the hook in rx/rx.c
    std::ifstream patch(fs::path(out) / "integration.patch");
    std::stringstream p;
    p << patch.rdbuf();
    EXPECT_NE(p.str().find("+    neatpilotRxInit(&"), std::string::npos);
    return (fs::path(out) / image).string();
  }

  void startSitl(const std::string& image, int port) {
    ASSERT_FALSE(nptest::waitForTcpPort(port, 0.1)) << "something already listens on " << port;
    const fs::path run = dir_ / "run";
    fs::create_directories(run);
    ::setenv("NEATPILOT_NET_LOG", (run / "net.log").c_str(), 1);
    sitl_ = std::make_unique<nptest::BackgroundProcess>(std::vector<std::string>{image},
                                                        run.string(), (run / "sitl.log").string());
    ASSERT_TRUE(nptest::waitForTcpPort(port, 15)) << "SITL did not open its MSP port";
  }

  fs::path dir_;
  std::unique_ptr<nptest::BackgroundProcess> sitl_;
};

TEST_F(FirmwareBuild, BetaflightSitlFliesTheNetworkBuiltIntoIt) {
  const char* tree = std::getenv("NEATPILOT_BETAFLIGHT_TREE");
  if (!tree || !*tree) GTEST_SKIP() << "set NEATPILOT_BETAFLIGHT_TREE=/path/to/betaflight to run";
  ASSERT_EQ(gitStatus(tree), "") << tree << " must be clean";
  const auto image = buildSitl(tree, "betaflight", "steepened_imu.json", "", "betaflight_SITL.elf");
  ASSERT_TRUE(fs::exists(image));
  startSitl(image, 5761);
  const auto r =
      nptest::runProcess({NEATPILOT_EXE, "fly", "--fc", "betaflight-sitl", "--pilot", "firmware",
                          "--duration", "5", "--json", "--log-level", "warn"},
                         120);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["end"], "completed");
  // about 100 network steps a second once armed (one per RC frame); the sticks are the network's
  const auto steps = readNetLog(dir_ / "run" / "net.log", 6);
  ASSERT_GT(steps.size(), 300u);
  int throttle_up = 0;
  for (const auto& s : steps) throttle_up += s.rc[0] > 1100;
  EXPECT_GT(throttle_up, 100);
  EXPECT_EQ(mismatches((dir_ / "export").string(), steps), 0);
}

TEST_F(FirmwareBuild, InavSitlFliesTheRobustPilotOnItsGpsFix) {
  const char* tree = std::getenv("NEATPILOT_INAV_TREE");
  if (!tree || !*tree) GTEST_SKIP() << "set NEATPILOT_INAV_TREE=/path/to/inav to run";
  ASSERT_EQ(gitStatus(tree), "") << tree << " must be clean";
  const std::string config =
      std::string(NEATPILOT_SOURCE_DIR) + "/configs/experiments/hover_robust.ini";
  const auto image = buildSitl(tree, "inav", "hover_robust.json", config, "SITL.elf");
  ASSERT_TRUE(fs::exists(image));
  startSitl(image, 5760);
  const auto r =
      nptest::runProcess({NEATPILOT_EXE, "fly", "--fc", "inav-sitl", "--pilot", "firmware",
                          "--config", config, "--duration", "10", "--json", "--log-level", "warn"},
                         180);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["end"], "completed");
  // 6 IMU inputs, then target_body, velocity_body and target_integral_body (3 each)
  const auto steps = readNetLog(dir_ / "run" / "net.log", 15);
  ASSERT_GT(steps.size(), 500u);
  // the GPS fix reached the network: without one its nine position inputs read zero, with one
  // the centimetre offsets and speeds of a hover are seldom all zero at once
  int with_fix = 0;
  for (const auto& s : steps) {
    bool any = false;
    for (std::size_t i = 6; i < 15; ++i) any = any || s.in[i] != 0;
    with_fix += any;
  }
  EXPECT_GT(with_fix, static_cast<int>(steps.size()) / 2);
  EXPECT_EQ(mismatches((dir_ / "export").string(), steps), 0);
}

}  // namespace
