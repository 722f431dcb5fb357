// `neatpilot fly` as a user runs it: over the loopback, and over the real serial path to a
// `neatpilot vfc --pty` running as a second process.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "replay_fc.hpp"
#include "run_process.hpp"
#include "vfc_device.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

std::string tempPath(const std::string& name) {
  return (fs::temp_directory_path() / ("neatpilot_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// a virtual FC in its own process on a fresh pty
class VfcProcess : public nptest::VfcDevice {
 public:
  VfcProcess()
      : VfcDevice({NEATPILOT_EXE, "vfc", "--pty"}, fs::temp_directory_path().string(),
                  tempPath("vfc.log")) {}
};

std::vector<std::vector<double>> readCsv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    // every field, empty ones (an estimate not reported) and a trailing one included, as NaN
    // when it is not a number
    std::vector<double> row;
    for (std::size_t begin = 0;;) {
      const auto end = std::min(line.find(',', begin), line.size());
      const std::string cell = line.substr(begin, end - begin);
      row.push_back(!cell.empty() && std::isdigit(static_cast<unsigned char>(cell.back()))
                        ? std::stod(cell)
                        : std::nan(""));
      if (end == line.size()) break;
      begin = end + 1;
    }
    rows.push_back(row);
  }
  return rows;
}

// the telemetry columns, in order
std::vector<std::string> header(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) names.push_back(cell);
  return names;
}

std::size_t column(const std::string& path, const std::string& name) {
  const auto names = header(path);
  const auto it = std::find(names.begin(), names.end(), name);
  EXPECT_NE(it, names.end()) << name;
  return static_cast<std::size_t>(it - names.begin());
}

// the fc_mode column of every row
std::vector<std::string> modes(const std::string& path) {
  const auto k = column(path, "fc_mode");
  std::ifstream in(path);
  std::vector<std::string> out;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    for (std::size_t i = 0; i <= k; ++i) std::getline(ss, cell, ',');
    out.push_back(cell);
  }
  return out;
}

// Waits (up to `limit_s` of the machine's time) until the flight's telemetry shows it armed; the
// flight's own record, not a sleep, says when a test may go on.
bool waitUntilArmed(const std::string& csv, double limit_s) {
  for (int i = 0; i < static_cast<int>(limit_s / 0.05); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::ifstream in(csv);
    std::string header;
    if (!std::getline(in, header)) continue;
    std::size_t column = 0;
    for (std::size_t at = 0; at < header.find(",armed,"); at = header.find(',', at) + 1) ++column;
    const auto rows = readCsv(csv);
    // the last line may be half written
    if (rows.size() > 1 && rows[rows.size() - 2].size() > column &&
        rows[rows.size() - 2][column] == 1.0) {
      return true;
    }
  }
  return false;
}

nlohmann::json fcInfo(const std::string& pty) {
  const auto r = nptest::runProcess({NEATPILOT_EXE, "fc-info", "--fc", "serial:" + pty, "--json"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json{};
}

TEST(Fly, LoopbackHoverWithTelemetry) {
  const auto csv = tempPath("loopback.csv");
  const auto r =
      nptest::runProcess({NEATPILOT_EXE, "fly", "--json", "--telemetry", csv, "--duration", "20"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["end"], "completed");
  EXPECT_TRUE(j["armed"].get<bool>());
  EXPECT_LT(j["events"]["max_distance_after_takeoff_m"].get<double>(), 0.3);
  const auto rows = readCsv(csv);
  EXPECT_EQ(rows.size(), 2000u);
  EXPECT_NEAR(rows.back()[3], 1.5, 0.3);  // z near the target at the end
  const auto m = modes(csv);
  EXPECT_EQ(m.front(), "disarmed");
  EXPECT_EQ(m.back(), "angle");
  // the virtual FC's own altitude (MSP_ALTITUDE, polled while armed): none before it armed,
  // then the height above where it armed
  const auto alt = column(csv, "fc_altitude_m");
  const auto z = column(csv, "z_m");
  EXPECT_TRUE(std::isnan(rows.front()[alt]));
  EXPECT_NEAR(rows.back()[alt], rows.back()[z] - rows.front()[z], 0.2);
  EXPECT_FALSE(std::isnan(rows.back()[column(csv, "fc_roll_deg")]));
  fs::remove(csv);
}

// the FC's estimates against the truth in a hover and then a dash to a target 5 m east, which
// tilts the quad past 20 degrees: a sign or axis slip would read as twice the tilt
TEST(Fly, ReportsHowFarTheFcsEstimatesAreFromTheTruth) {
  const auto r = nptest::runProcess({NEATPILOT_EXE, "fly", "--json", "--duration", "15", "--set",
                                     "scenario.target_x_m=5", "--set", "scenario.target_y_m=-2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& a = j["fc_estimates"]["attitude"];
  EXPECT_GT(a["samples"].get<int>(), 5000);
  EXPECT_GT(a["max_true_tilt_deg"].get<double>(), 20.0);
  EXPECT_GT(a["banked_samples"].get<int>(), 50);
  EXPECT_LT(a["banked_error_max_deg"].get<double>(), 5.0);
  EXPECT_LT(a["error_mean_deg"].get<double>(), 3.0);
  const auto& h = j["fc_estimates"]["altitude"];
  EXPECT_GT(h["samples"].get<int>(), 100);
  EXPECT_LT(h["error_max_m"].get<double>(), 0.5);
}

// write errors are failures: telemetry to a full device, and results to a full stdout
TEST(Fly, WriteErrorsFailTheCommand) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  auto r = nptest::runProcess(
      {NEATPILOT_EXE, "fly", "--duration", "2", "--telemetry", "/dev/full", "--json"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("/dev/full"), std::string::npos) << r.err;
  // the shell only redirects; the executable's path reaches it as an argument ($0)
  r = nptest::runProcess(
      {"/bin/sh", "-c", "\"$0\" fly --duration 2 --json > /dev/full", NEATPILOT_EXE});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("stdout"), std::string::npos) << r.err;
}

TEST(Fly, TelemetryNamesTheFcMode) {
  const auto csv = tempPath("acro.csv");
  const auto r = nptest::runProcess(
      {NEATPILOT_EXE, "fly", "--telemetry", csv, "--duration", "2", "--set", "fc.mode=acro"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = modes(csv);
  EXPECT_EQ(m.front(), "disarmed");
  EXPECT_EQ(m.back(), "acro");
  fs::remove(csv);
}

TEST(Fly, AHeldStartThatNeverArmsFailsWithTheReason) {
  // an airborne start waits for the FC to arm; with AUX1 raised only after the 10 s limit it
  // never does
  const auto r = nptest::runProcess({NEATPILOT_EXE, "fly", "--duration", "3", "--set",
                                     "scenario.start_z_m=1.5", "--set", "scenario.arm_at_s=10"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("did not arm"), std::string::npos) << r.err;
}

TEST(Fly, AnFcWithoutAnArmRangeIsRefusedUnlessProvisioned) {
  const std::string port = std::to_string(20000 + (::getpid() + 7) % 20000);
  const auto log = tempPath("vfc_noarm.log");
  nptest::BackgroundProcess vfc({NEATPILOT_EXE, "vfc", "--tcp", port, "--no-arm-range"},
                                fs::temp_directory_path().string(), log);
  ASSERT_TRUE(nptest::waitForTcpPort(std::stoi(port), 5));
  const std::string fc = "tcp:127.0.0.1:" + port;
  auto r = nptest::runProcess({NEATPILOT_EXE, "fly", "--fc", fc, "--duration", "3"}, 60);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("lacks ARM on AUX1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--provision"), std::string::npos) << r.err;
  r = nptest::runProcess(
      {NEATPILOT_EXE, "fly", "--fc", fc, "--duration", "3", "--provision", "--json"}, 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["armed"].get<bool>());
  // the range was saved: the next flight needs no --provision
  r = nptest::runProcess({NEATPILOT_EXE, "fly", "--fc", fc, "--duration", "2", "--json"}, 60);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  fs::remove(log);
}

TEST(Fly, SerialPtyToASecondProcessArmsHoversAndDisarms) {
  VfcProcess vfc;
  ASSERT_FALSE(vfc.path().empty()) << "vfc printed no pty path";
  const auto csv = tempPath("pty.csv");
  const auto r = nptest::runProcess({NEATPILOT_EXE, "fly", "--fc", "serial:" + vfc.path(),
                                     "--duration", "12", "--json", "--telemetry", csv},
                                    120);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["end"], "completed");
  EXPECT_DOUBLE_EQ(j["flown_s"].get<double>(), 12.0);
  EXPECT_TRUE(j["armed"].get<bool>());
  // what the real-time path guarantees whatever else runs on the machine: the frames, arming,
  // a whole flight, disarming. How well it hovers depends on the load here (seen: 0.41 m at most
  // with both cores busy, 0.2 m idle); the lockstep flight tests judge hover quality
  EXPECT_GT(j["link"]["exchanges"].get<int>(), 1150);  // hitl.period_ms 10: 1,200 in 12 s
  EXPECT_EQ(j["link"]["error_replies"], 0);
  EXPECT_EQ(j["link"]["missed_replies"], 0);
  // afterwards the FC is disarmed and out of HITL
  const auto info = fcInfo(vfc.path());
  EXPECT_FALSE(info["armed"].get<bool>());
  EXPECT_FALSE(info["hitl_active"].get<bool>());
  fs::remove(csv);
}

// a flight over the vfc's pseudo-terminal in the background, its telemetry in `csv` and its
// output in `log`
nptest::BackgroundProcess flyOverPty(const std::string& pty, const std::string& csv,
                                     const std::string& log) {
  return nptest::BackgroundProcess(
      {NEATPILOT_EXE, "fly", "--fc", "serial:" + pty, "--telemetry", csv},
      fs::temp_directory_path().string(), log);
}

TEST(Fly, KillingTheFcEndsTheFlightAndKeepsTelemetry) {
  VfcProcess vfc;
  ASSERT_FALSE(vfc.path().empty());
  const auto csv = tempPath("killed.csv");
  const auto log = tempPath("killed.log");
  auto fly = flyOverPty(vfc.path(), csv, log);
  // killed once the flight has flown 2 s by its own clock (the file is flushed every 0.1 s), so
  // that a slow start on a loaded machine does not shorten the flight the test expects
  double seen_s = 0;
  for (int i = 0; i < 600 && seen_s < 2.0; ++i) {
    std::this_thread::sleep_for(50ms);
    const auto so_far = readCsv(csv);
    // the last line may be half written
    if (so_far.size() > 1) seen_s = so_far[so_far.size() - 2][0];
  }
  ASSERT_GE(seen_s, 2.0) << "the flight never got going";
  vfc.process().signal(SIGKILL);
  EXPECT_EQ(fly.waitExit(30), 1) << "the flight did not end when its FC vanished";
  std::ifstream in(log);
  const std::string out((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(out.find("telemetry kept"), std::string::npos) << out;
  const auto rows = readCsv(csv);
  ASSERT_FALSE(rows.empty());
  EXPECT_GE(rows.back()[0], seen_s);  // rows up to the moment the FC vanished
  EXPECT_LT(rows.back()[0], seen_s + 1.0);
  fs::remove(csv);
  fs::remove(log);
}

// Ctrl-C, and the signals a bench session ends with otherwise: a closed terminal or dropped ssh
// (SIGHUP), kill (SIGTERM), Ctrl-\ (SIGQUIT)
TEST(Fly, EndingSignalsDisarmAndLeaveHitlBeforeExiting) {
  for (const int sig : {SIGINT, SIGHUP, SIGTERM, SIGQUIT}) {
    SCOPED_TRACE(sig);
    VfcProcess vfc;
    ASSERT_FALSE(vfc.path().empty());
    const auto log = tempPath("signal.log");
    const auto csv = tempPath("signal.csv");
    auto fly = flyOverPty(vfc.path(), csv, log);
    ASSERT_TRUE(waitUntilArmed(csv, 60)) << "the flight never armed";
    fly.signal(sig);
    EXPECT_EQ(fly.waitExit(30), 130);
    const auto info = fcInfo(vfc.path());
    EXPECT_FALSE(info["armed"].get<bool>());
    EXPECT_FALSE(info["hitl_active"].get<bool>());
    fs::remove(log);
    fs::remove(csv);
  }
}

TEST(Fly, OverTcpToTheVirtualFc) {
  const std::string port = std::to_string(20000 + ::getpid() % 20000);
  const auto log = tempPath("vfc_tcp.log");
  nptest::BackgroundProcess vfc({NEATPILOT_EXE, "vfc", "--tcp", port},
                                fs::temp_directory_path().string(), log);
  ASSERT_TRUE(nptest::waitForTcpPort(std::stoi(port), 5));
  const auto r = nptest::runProcess(
      {NEATPILOT_EXE, "fly", "--fc", "tcp:127.0.0.1:" + port, "--duration", "8", "--json"}, 60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["end"], "completed");
  EXPECT_TRUE(j["armed"].get<bool>());
  // exchanged all flight long (how often depends on the machine's load)
  EXPECT_GT(j["link"]["exchanges"].get<double>(), 100.0);
  // the device has no network inside: a firmware pilot would fly centred sticks to the end
  const auto f = nptest::runProcess({NEATPILOT_EXE, "fly", "--fc", "tcp:127.0.0.1:" + port,
                                     "--pilot", "firmware", "--duration", "3"},
                                    60);
  EXPECT_EQ(f.exit_code, 2) << f.err;
  EXPECT_NE(f.err.find("virtual FC has none"), std::string::npos) << f.err;
  fs::remove(log);
}

TEST(Fly, ABetaflightBoardIsRefusedWithTheAlternatives) {
  auto bf = nptest::ReplayServer::pty();  // the replayed Betaflight answers like a board would
  const auto r = nptest::runProcess({NEATPILOT_EXE, "fly", "--fc", bf->address()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("takes no synthetic IMU"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("betaflight-sitl"), std::string::npos) << r.err;
  EXPECT_EQ(bf->fc().noise_bytes, 0u);  // nothing but MSP reached it
}

}  // namespace
