// fc-info and whole flights against a real Betaflight SITL. Runs when NEATPILOT_BETAFLIGHT_SITL
// names a SITL binary (built from Betaflight's sources with `make TARGET=SITL`), and skips
// otherwise. fc-info talks to a SITL the test starts; the flights pass the binary to neatpilot
// (--sitl-binary), which starts SITL, starts it again when its gyro loop never ran (a SITL that
// boots on a busy machine can stay in that state for good), and stops it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "run_process.hpp"
#include "sitl_binary.hpp"

namespace {

// the binary the environment names and a free MSP port, or the test is skipped
class BetaflightSitlBinary : public ::testing::Test {
 protected:
  void SetUp() override {
    bin_ = nptest::takeSitlBinary("NEATPILOT_BETAFLIGHT_SITL");
    if (bin_.empty())
      GTEST_SKIP() << "set NEATPILOT_BETAFLIGHT_SITL=/path/to/betaflight_SITL to run";
    ASSERT_TRUE(std::filesystem::exists(bin_)) << bin_;
    ASSERT_FALSE(nptest::waitForTcpPort(5761, 0.1)) << "something already listens on 5761";
  }

  std::string bin_;
};

// fc-info: this fixture starts the SITL itself, and neatpilot must not start another
class BetaflightSitl : public BetaflightSitlBinary {
 protected:
  void SetUp() override {
    BetaflightSitlBinary::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    // a fresh directory: SITL keeps its eeprom.bin in the working directory
    dir_ =
        std::filesystem::temp_directory_path() / ("neatpilot_sitl_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    sitl_ = std::make_unique<nptest::BackgroundProcess>(
        std::vector<std::string>{bin_}, dir_.string(), (dir_ / "sitl.log").string());
    ASSERT_TRUE(nptest::waitForTcpPort(5761, 15)) << "SITL did not open its MSP port";
  }
  void TearDown() override {
    sitl_.reset();
    // a failed test shows what SITL said of itself (its clock and arming flags, once a second)
    if (HasFailure() && !dir_.empty()) {
      std::ifstream log(dir_ / "sitl.log");
      std::string line;
      while (std::getline(log, line)) {
        if (line.find("[SITL]") != std::string::npos) std::cerr << line << "\n";
      }
    }
    if (!dir_.empty()) std::filesystem::remove_all(dir_);
  }

  std::filesystem::path dir_;
  std::unique_ptr<nptest::BackgroundProcess> sitl_;
};

// the flights: neatpilot starts and stops the SITL itself
class BetaflightSitlFlight : public BetaflightSitlBinary {
 protected:
  void TearDown() override {
    if (!bin_.empty()) {
      EXPECT_FALSE(nptest::waitForTcpPort(5761, 0.1)) << "SITL left running";
    }
  }
  std::vector<std::string> withSitl(std::vector<std::string> argv) const {
    argv.insert(argv.end(), {"--sitl-binary", bin_});
    return argv;
  }
};

void expectFreshSitl(const nptest::ProcessResult& r) {
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["variant"], "BTFL");
  EXPECT_EQ(j["target"], "SITL");
  EXPECT_EQ(j["api_version"].get<std::string>().substr(0, 2), "1.");
  EXPECT_FALSE(j["armed"].get<bool>());
  // with no RC and no fdm a fresh SITL cannot arm, and every reason has a name
  ASSERT_FALSE(j["arming_disable_flags"].empty());
  for (const auto& f : j["arming_disable_flags"]) {
    EXPECT_NE(f.get<std::string>().substr(0, 3), "BIT") << f;
  }
  EXPECT_EQ(j["link"]["timeouts"], 0);
}

TEST_F(BetaflightSitl, FcInfoV1) {
  expectFreshSitl(
      nptest::runProcess({NEATPILOT_EXE, "fc-info", "--fc", "betaflight-sitl", "--json"}));
  EXPECT_TRUE(sitl_->running());
}

TEST_F(BetaflightSitl, FcInfoV2) {
  expectFreshSitl(nptest::runProcess({NEATPILOT_EXE, "fc-info", "--fc", "tcp:127.0.0.1:5761",
                                      "--set", "msp.version=2", "--json"}));
}

// what the real-time path guarantees whatever else runs on the machine: set-up lets SITL arm (its
// boot grace passes by a clock that our packets do not slow), a whole flight, the exchanges. How
// well it hovers depends on the load (the host's pacing against SITL's clock); the lockstep flight
// tests judge hover quality
TEST_F(BetaflightSitlFlight, ArmsAndFliesAWholeFlightWithTheBaselinePilot) {
  const auto r = nptest::runProcess(
      withSitl({NEATPILOT_EXE, "fly", "--fc", "betaflight-sitl", "--json", "--log-level", "warn"}),
      240);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["end"], "completed");
  EXPECT_DOUBLE_EQ(j["flown_s"].get<double>(), 45.0);
  EXPECT_TRUE(j["armed"].get<bool>());
  EXPECT_EQ(j["events"]["ground_touchdowns"], 0);
  // one per 2 ms of flight when the host keeps up; a loaded host runs fewer, never none
  EXPECT_GT(j["link"]["exchanges"].get<double>(), 0.25 * 45 / 0.002);
}

// SITL's clock follows the fdm timestamps: at sitl.speed=2 SITL learns the rate from them and
// flies a whole flight. How close the host comes to 2x depends on the machine's load (fly warns
// when it falls short), so the test asserts the flight, not the pace. At 2x a stall of 75 ms
// trips SITL's RX loss, and on a busy 2-core machine about one 45 s flight in six ended in an RX
// failsafe inside SITL (docs/backends.md); a short flight gets a second attempt for that reason
// only.
TEST_F(BetaflightSitlFlight, FliesAWholeFlightOnTwiceRealTimeStamps) {
  nlohmann::json j;
  for (int attempt = 0; attempt < 2; ++attempt) {
    const auto r = nptest::runProcess(
        withSitl({NEATPILOT_EXE, "fly", "--fc", "betaflight-sitl", "--json", "--duration", "20",
                  "--set", "sitl.speed=2", "--log-level", "warn"}),
        180);
    j = nlohmann::json::parse(r.out);
    if (r.exit_code == 0) break;
    // SITL disarming itself ends the flight with exit 1 and its flags; anything else is a
    // failure
    ASSERT_EQ(j["end"], "fc disarmed") << r.err;
    ASSERT_EQ(r.exit_code, 1);
    std::cerr << "SITL disarmed in flight (" << j["fc_disarm_reason"] << "), flying again\n";
  }
  EXPECT_EQ(j["end"], "completed");
  EXPECT_FALSE(j.contains("fc_disarm_reason"));
  EXPECT_DOUBLE_EQ(j["flown_s"].get<double>(), 20.0);
  EXPECT_TRUE(j["armed"].get<bool>());
  EXPECT_EQ(j["events"]["ground_touchdowns"], 0);
}

// evaluate flies episode after episode against one SITL (each reconnects, sets the pilot's angle
// limit and waits until SITL may arm): the shipped champion, twice at 1x. How well it hovers
// depends on the machine's load; what the path guarantees is that every flight is flown, armed,
// and either completes or ends with SITL's own disarm reported.
TEST_F(BetaflightSitlFlight, EvaluateFliesTheChampionEpisodeAfterEpisode) {
  const std::string src = NEATPILOT_SOURCE_DIR;
  const auto r =
      nptest::runProcess(withSitl({NEATPILOT_EXE, "evaluate", "--fc", "betaflight-sitl", "--config",
                                   src + "/configs/experiments/hover_robust.ini", "--pilot",
                                   "genome:" + src + "/tests/testdata/genomes/hover_robust.json",
                                   "--episodes", "2", "--no-reference", "--set",
                                   "scenario.duration_s=20", "--json", "--log-level", "warn"}),
                         240);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& row = j["rows"][0];
  EXPECT_EQ(row["flights"], 2);
  EXPECT_EQ(row["not_armed"], 0);
  EXPECT_EQ(row["link_lost"], 0);
  EXPECT_EQ(row["completed"].get<int>() + row["fc_disarmed"].get<int>(), 2);
}

}  // namespace
