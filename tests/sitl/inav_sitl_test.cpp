// Real INAV 9 in the loop: fc-info, provisioning a fresh eeprom, the baseline pilot and an evolved
// champion flown over HITL. Runs when NEATPILOT_INAV_SITL names INAV's SITL binary (built from
// INAV's sources with cmake -DSITL=ON), and skips otherwise. These flights run in real time, so
// they check what the real-time path guarantees (provisioned, armed, flown to the end, the link
// kept), not how closely the quad hovers on a loaded machine.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "neatpilot/hil/session/session.hpp"
#include "pty_tcp_bridge.hpp"
#include "run_process.hpp"
#include "sitl_binary.hpp"

namespace {

class InavSitl : public ::testing::Test {
 protected:
  void SetUp() override {
    // this fixture starts the SITL itself: neatpilot must not start another
    bin_ = nptest::takeSitlBinary("NEATPILOT_INAV_SITL");
    if (bin_.empty()) GTEST_SKIP() << "set NEATPILOT_INAV_SITL=/path/to/SITL.elf to run";
    ASSERT_TRUE(std::filesystem::exists(bin_)) << bin_;
    // a fresh directory: SITL keeps its eeprom.bin in the working directory
    dir_ = std::filesystem::temp_directory_path() /
           ("neatpilot_inav_sitl_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    startSitl();
  }
  // a SITL fresh from boot, on the eeprom in dir_
  void startSitl() {
    ASSERT_FALSE(nptest::waitForTcpPort(5760, 0.1)) << "something already listens on 5760";
    sitl_ = std::make_unique<nptest::BackgroundProcess>(
        std::vector<std::string>{bin_}, dir_.string(), (dir_ / "sitl.log").string());
    ASSERT_TRUE(nptest::waitForTcpPort(5760, 15)) << "SITL did not open its MSP port";
    // it listens a moment before its MSP task answers
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  }
  void TearDown() override {
    sitl_.reset();
    if (!dir_.empty()) std::filesystem::remove_all(dir_);
  }

  static nlohmann::json flown(const nptest::ProcessResult& r) {
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["end"], "completed") << j["reason"];
    EXPECT_TRUE(j["armed"].get<bool>());
    EXPECT_EQ(j["link"]["timeouts"], 0);
    EXPECT_EQ(j["link"]["error_replies"], 0);
    return j;
  }

  std::string bin_;
  std::filesystem::path dir_;
  std::unique_ptr<nptest::BackgroundProcess> sitl_;
};

TEST_F(InavSitl, FcInfoNamesAFreshSitl) {
  const auto r = nptest::runProcess({NEATPILOT_EXE, "fc-info", "--fc", "inav-sitl", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["variant"], "INAV");
  EXPECT_EQ(j["target"], "SITL");
  EXPECT_FALSE(j["armed"].get<bool>());
  ASSERT_FALSE(j["arming_disable_flags"].empty());
  for (const auto& f : j["arming_disable_flags"]) {
    EXPECT_NE(f.get<std::string>().substr(0, 3), "BIT") << f;
  }
}

// lockstep reboots the FC before each episode: only neatpilot's virtual FC may be driven so
TEST_F(InavSitl, LockstepIsRefusedForAnFcOnItsOwnClock) {
  const auto r = nptest::runProcess({NEATPILOT_EXE, "fly", "--fc", "tcp:127.0.0.1:5760", "--set",
                                     "hitl.lockstep=true", "--duration", "5", "--json"},
                                    60);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("runs on its own clock"), std::string::npos) << r.err;
  // nothing was changed: the SITL still answers as fresh from boot
  const auto info = nptest::runProcess({NEATPILOT_EXE, "fc-info", "--fc", "inav-sitl", "--json"});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_FALSE(nlohmann::json::parse(info.out)["armed"].get<bool>());
}

TEST_F(InavSitl, AFreshEepromIsProvisionedAndTheBaselineFliesIt) {
  // a fresh eeprom has no mixer and a serial receiver: tcp: refuses it and says what to do
  auto r = nptest::runProcess(
      {NEATPILOT_EXE, "fly", "--fc", "tcp:127.0.0.1:5760", "--duration", "5", "--json"}, 60);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--provision"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("mixer"), std::string::npos) << r.err;
  // inav-sitl provisions, reboots, reconnects and flies in one run
  r = nptest::runProcess({NEATPILOT_EXE, "fly", "--fc", "inav-sitl", "--duration", "15", "--json"},
                         120);
  auto j = flown(r);
  EXPECT_GT(j["task"]["measures"]["time_near_target_s"].get<double>(), 0.0);
  // provisioned, the same SITL flies over plain TCP too
  r = nptest::runProcess({NEATPILOT_EXE, "fly", "--fc", "tcp:127.0.0.1:5760", "--set",
                          "hitl.period_ms=2", "--duration", "10", "--json"},
                         120);
  j = flown(r);
  EXPECT_GT(j["link"]["exchanges"].get<int>(), 1000);
}

// A board's HITL rate, 100 Hz, on a SITL fresh from boot: INAV's gravity calibration judges the
// accelerometer's spread, which must be that of a sensor read at 100 Hz (the mean of its
// samples), not of one 1 kHz sample; with the latter it never ends and INAV never arms.
TEST_F(InavSitl, ASitlFreshFromBootArmsAtTheRateOfAUsbBoard) {
  auto r = nptest::runProcess(
      {NEATPILOT_EXE, "fly", "--fc", "inav-sitl", "--duration", "5", "--json"}, 120);
  flown(r);
  sitl_.reset();
  startSitl();
  r = nptest::runProcess(
      {NEATPILOT_EXE, "fly", "--fc", "tcp:127.0.0.1:5760", "--duration", "15", "--json"}, 120);
  const auto j = flown(r);
  // 100 exchanges per simulated second (a USB board's rate, not the physics' 1 kHz), counted, so
  // that a busy machine cannot change it; a held start adds its arming exchanges, at most
  // max_arming_s of them
  const double exchanges = j["link"]["exchanges"].get<double>();
  const double flown_s = j["flown_s"].get<double>();
  const double max_arming_s = hil::SessionSpec{}.max_arming_s;
  EXPECT_GE(exchanges, 100 * flown_s - 1);
  EXPECT_LE(exchanges, 100 * (flown_s + max_arming_s) + 1);
  EXPECT_GT(j["task"]["measures"]["time_near_target_s"].get<double>(), 0.0);
}

// The path a USB board takes: INAV over a serial device (termios, not a socket), here a
// pseudo-terminal relayed to SITL's first UART on TCP 5760. SITL names itself by its board id,
// so it arms without --props-off (it has no motors); the flight ends disarmed with HITL off.
TEST_F(InavSitl, TheSerialPathArmsFliesAndLeavesHitl) {
  // provisioned first over TCP (a fresh eeprom has no mixer); calibration takes a few seconds
  auto r = nptest::runProcess(
      {NEATPILOT_EXE, "fly", "--fc", "inav-sitl", "--duration", "8", "--json"}, 120);
  flown(r);
  nptest::PtyTcpBridge bridge(5760);
  const std::string fc = "serial:" + bridge.devicePath();
  r = nptest::runProcess({NEATPILOT_EXE, "fc-info", "--fc", fc, "--json"}, 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["target"], "SITL");
  r = nptest::runProcess({NEATPILOT_EXE, "fly", "--fc", fc, "--duration", "15", "--json"}, 120);
  const auto j = flown(r);
  EXPECT_GT(j["link"]["exchanges"].get<int>(), 500);
  EXPECT_GT(j["task"]["measures"]["time_near_target_s"].get<double>(), 0.0);
  r = nptest::runProcess({NEATPILOT_EXE, "fc-info", "--fc", fc, "--json"}, 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto info = nlohmann::json::parse(r.out);
  EXPECT_FALSE(info["armed"].get<bool>());
  EXPECT_FALSE(info["hitl_active"].get<bool>());
  EXPECT_GT(bridge.bytesToPort(), 10000u);
}

// A board provisioned in one run: a fresh eeprom behind a serial device. --provision saves the
// settings and reboots the FC; SITL re-executes itself, its port closes and comes back (the
// bridge connects again, as a USB board enumerates again), and the same run waits for it and
// flies. The settings were saved: after a power cycle the board flies without --provision.
TEST_F(InavSitl, ProvisioningABoardBehindASerialPortFliesInOneRun) {
  nptest::PtyTcpBridge bridge(5760);
  const std::string fc = "serial:" + bridge.devicePath();
  auto r = nptest::runProcess(
      {NEATPILOT_EXE, "fly", "--fc", fc, "--provision", "--duration", "10", "--json"}, 180);
  auto j = flown(r);
  EXPECT_GE(bridge.reconnects(), 1) << "the FC never rebooted";
  EXPECT_NE(r.err.find("the FC rebooted with them"), std::string::npos) << r.err;
  EXPECT_GT(j["link"]["exchanges"].get<int>(), 300);
  sitl_.reset();
  startSitl();
  r = nptest::runProcess({NEATPILOT_EXE, "fly", "--fc", fc, "--duration", "10", "--json"}, 120);
  flown(r);
}

// INAV's own attitude (the HITL reply) and altitude (MSP_ALTITUDE) from our IMU and baro, against
// the truth: in a hover, then in a dash to a target 5 m east and 2 m south that banks the quad
// 16-21 degrees. A frame or sign slip in the sensor feed would read as twice the tilt.
TEST_F(InavSitl, ItsEstimatesMatchTheTruthInAHoverAndABank) {
  // an accelerometer without bias, as a calibrated board's: INAV does not calibrate one in HITL,
  // and its estimator turns a vertical bias b into an altitude error near b / 0.35^2 (its baro
  // weight), 1.6 m for our default 0.2 m/s^2 (README, INAV SITL)
  auto r =
      nptest::runProcess({NEATPILOT_EXE, "fly", "--fc", "inav-sitl", "--duration", "25", "--set",
                          "scenario.target_x_m=5", "--set", "scenario.target_y_m=-2", "--set",
                          "imu.acc_bias_sigma=0", "--set", "imu.acc_random_walk=0", "--json"},
                         120);
  const auto j = flown(r);
  // a motor in the wrong place flips the quad at takeoff, a reversed yaw mix turns it away from
  // its heading: neither in a hover and a 20 degree dash
  EXPECT_EQ(j["events"]["ground_touchdowns"], 0);
  EXPECT_EQ(j["events"]["alignment_events"], 0);
  const auto& a = j["fc_estimates"]["attitude"];
  // 21 degrees at most on an idle machine, 18 with both cores busy
  EXPECT_GT(a["max_true_tilt_deg"].get<double>(), 16.0);
  EXPECT_GT(a["banked_samples"].get<int>(), 10);
  // a slip would read as twice the tilt; on an idle machine the error stays near 2
  // degrees, and with both cores busy INAV's reply lags the truth by up to about 8 in the bank
  EXPECT_LT(a["banked_error_max_deg"].get<double>(), 12.0);
  EXPECT_LT(a["error_mean_deg"].get<double>(), 4.0);
  // a baro that is inverted, mis-scaled or zeroed in the air would stray by metres
  const auto& h = j["fc_estimates"]["altitude"];
  EXPECT_GT(h["samples"].get<int>(), 100);
  EXPECT_LT(h["error_max_m"].get<double>(), 0.5);
}

// INAV keeps its estimator's state from one HITL session to the next (seen: its altitude
// estimate tens of metres off on the ground a few seconds after a flight, which holds the next
// one on the ground), so evaluate reboots the SITL before each episode (it execs itself again
// and logs a reset), as the loopback starts each episode from power-on;
// sitl.fresh_each_episode = false flies them in one boot.
TEST_F(InavSitl, EachEpisodeMeetsASitlFreshFromBoot) {
  auto resets = [&] {
    std::ifstream log(dir_ / "sitl.log");
    int n = 0;
    for (std::string line; std::getline(log, line);) n += line.find("[SYSTEM] Reset") != line.npos;
    return n;
  };
  // provisioned first (that reboots once)
  flown(nptest::runProcess({NEATPILOT_EXE, "fly", "--fc", "inav-sitl", "--duration", "5", "--json"},
                           120));
  const std::vector<std::string> evaluate{NEATPILOT_EXE,
                                          "evaluate",
                                          "--pilot",
                                          "baseline",
                                          "--fc",
                                          "inav-sitl",
                                          "--episodes",
                                          "2",
                                          "--no-reference",
                                          "--set",
                                          "scenario.duration_s=6",
                                          "--json"};
  auto row = [](const nptest::ProcessResult& r) {
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out)["rows"][0];
  };
  auto one_boot = evaluate;
  one_boot.insert(one_boot.end() - 1, {"--set", "sitl.fresh_each_episode=false"});
  int before = resets();
  EXPECT_EQ(row(nptest::runProcess(one_boot, 240))["flights"], 2);
  EXPECT_EQ(resets() - before, 0);
  // whatever those flights left in INAV's estimator, each episode now starts from a boot
  before = resets();
  EXPECT_EQ(row(nptest::runProcess(evaluate, 240))["completed"], 2);
  EXPECT_EQ(resets() - before, 2);
}

TEST_F(InavSitl, AnEvolvedChampionFliesIt) {
  const std::string src = NEATPILOT_SOURCE_DIR;
  const auto r = nptest::runProcess(
      {NEATPILOT_EXE, "fly", "--fc", "inav-sitl", "--config",
       src + "/configs/experiments/hover_robust.ini", "--pilot",
       "genome:" + src + "/tests/testdata/genomes/hover_robust.json", "--duration", "15", "--json"},
      120);
  flown(r);
}

}  // namespace
