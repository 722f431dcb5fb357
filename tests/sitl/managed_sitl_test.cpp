// SITL firmware that neatpilot starts and stops itself (--sitl-binary): each backend flies from
// nothing running and leaves no firmware process behind, also when interrupted at any moment.
// The flights run when NEATPILOT_BETAFLIGHT_SITL / NEATPILOT_INAV_SITL name the binaries; the
// refusals (a missing binary, a busy port, a binary that dies) run everywhere.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "run_process.hpp"
#include "sitl_binary.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// processes whose executable is `binary`
int processesOf(const std::string& binary) {
  int n = 0;
  const auto wanted = fs::weakly_canonical(binary);
  std::error_code ec;
  for (const auto& p : fs::directory_iterator("/proc", ec)) {
    std::error_code link_ec;
    const auto exe = fs::read_symlink(p.path() / "exe", link_ec);
    if (!link_ec && exe == wanted) ++n;
  }
  return n;
}

// waits up to 5 s for the count to fall to 0 (a killed neatpilot's child dies by its signal)
int processesLeft(const std::string& binary) {
  for (int i = 0; i < 50 && processesOf(binary) > 0; ++i) std::this_thread::sleep_for(100ms);
  return processesOf(binary);
}

int sitlDirectories() {
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path())) {
    const auto name = e.path().filename().string();
    if (name.rfind("neatpilot-sitl-" + std::to_string(::getpid()), 0) == 0) ++n;
  }
  return n;
}

// a flight from nothing running, then the same cut by each signal at several moments
// (starting, setting up, flying): every one leaves no firmware process behind. Returns the
// uninterrupted run's JSON.
nlohmann::json flyAndInterrupt(const std::string& binary, const std::vector<std::string>& fly) {
  EXPECT_EQ(processesOf(binary), 0) << "a SITL of this binary already runs";
  auto argv = fly;
  argv.insert(argv.end(), {"--sitl-binary", binary, "--json", "--log-level", "warn"});
  const auto r = nptest::runProcess(argv, 240);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(processesLeft(binary), 0);
  EXPECT_EQ(sitlDirectories(), 0) << "a finished flight keeps no working directory";
  for (const auto& [sig, after] :
       {std::pair{SIGINT, 0.05}, std::pair{SIGINT, 1.5}, std::pair{SIGTERM, 4.0},
        std::pair{SIGHUP, 8.0}, std::pair{SIGKILL, 3.0}}) {
    nptest::BackgroundProcess p(argv, fs::current_path().string(),
                                (fs::temp_directory_path() / "neatpilot_managed.log").string());
    std::this_thread::sleep_for(std::chrono::duration<double>(after));
    p.signal(sig);
    const int code = p.waitExit(30);
    if (sig != SIGKILL) {
      EXPECT_TRUE(code == 130 || code == 0) << sig << " after " << after << ": " << code;
    }
    EXPECT_EQ(processesLeft(binary), 0) << "signal " << sig << " after " << after << " s";
  }
  return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json{};
}

TEST(ManagedSitl, BetaflightFliesFromNothingAndLeavesNothing) {
  const auto bin = nptest::takeSitlBinary("NEATPILOT_BETAFLIGHT_SITL");
  if (bin.empty()) GTEST_SKIP() << "set NEATPILOT_BETAFLIGHT_SITL=/path/to/betaflight_SITL";
  const auto j =
      flyAndInterrupt(bin, {NEATPILOT_EXE, "fly", "--fc", "betaflight-sitl", "--duration", "10"});
  EXPECT_EQ(j.value("end", ""), "completed");
  EXPECT_TRUE(j.value("armed", false));
}

// Betaflight, too, carries its estimator's and filters' state from one flight to the next, so a
// SITL that neatpilot started is started again before each episode after the first (the
// loopback's FC powers up for each); sitl.fresh_each_episode = false keeps one process.
TEST(ManagedSitl, BetaflightIsStartedAgainForEachEpisode) {
  const auto bin = nptest::takeSitlBinary("NEATPILOT_BETAFLIGHT_SITL");
  if (bin.empty()) GTEST_SKIP() << "set NEATPILOT_BETAFLIGHT_SITL=/path/to/betaflight_SITL";
  auto launches = [&](const std::string& fresh) {
    const auto r = nptest::runProcess(
        {NEATPILOT_EXE, "evaluate", "--fc", "betaflight-sitl", "--sitl-binary", bin, "--pilot",
         "baseline", "--episodes", "2", "--no-reference", "--set", "scenario.duration_s=5", "--set",
         "sitl.fresh_each_episode=" + fresh, "--log-level", "debug", "--json"},
        240);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["rows"][0]["completed"], 2) << r.out;
    const auto logged = "started " + fs::absolute(bin).string();
    int n = 0;
    for (std::size_t at = 0; (at = r.err.find(logged, at)) != std::string::npos; ++at) {
      ++n;
    }
    return n;
  };
  EXPECT_EQ(launches("true"), 2);
  EXPECT_EQ(launches("false"), 1);
  EXPECT_EQ(processesLeft(bin), 0);
}

TEST(ManagedSitl, InavProvisionsAndEvaluatesFromNothingAndLeavesNothing) {
  const auto bin = nptest::takeSitlBinary("NEATPILOT_INAV_SITL");
  if (bin.empty()) GTEST_SKIP() << "set NEATPILOT_INAV_SITL=/path/to/SITL.elf";
  const auto j = flyAndInterrupt(bin, {NEATPILOT_EXE, "evaluate", "--fc", "inav-sitl", "--pilot",
                                       "baseline", "--episodes", "5", "--props-off", "--provision",
                                       "--no-reference", "--set", "scenario.duration_s=10"});
  ASSERT_TRUE(j.contains("rows"));
  EXPECT_EQ(j["rows"][0]["flights"], 5);
  EXPECT_EQ(j["rows"][0]["completed"], 5);
}

// a pilot of INAV's angle mode (fc.model = inav) with its own level loop: the fresh SITL is
// given that loop, keeps it through the reboot (checked after it) and flies
TEST(ManagedSitl, InavIsGivenTheLevelLoopOfAnInavModelPilot) {
  const auto bin = nptest::takeSitlBinary("NEATPILOT_INAV_SITL");
  if (bin.empty()) GTEST_SKIP() << "set NEATPILOT_INAV_SITL=/path/to/SITL.elf";
  const auto r = nptest::runProcess(
      {NEATPILOT_EXE, "fly", "--fc", "inav-sitl", "--sitl-binary", bin, "--props-off", "--duration",
       "6", "--set", "fc.model=inav", "--set", "fc.inav_level_p=25", "--set", "fc.inav_rc_expo=60",
       "--set", "fc.inav_max_rate_dps=300"},
      240);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  for (const char* item : {"mc_p_level = 25", "rc_expo = 60", "roll_rate = 30", "pitch_rate = 30",
                           "the SITL rebooted with them"}) {
    EXPECT_NE(r.err.find(item), std::string::npos) << item << " in " << r.err;
  }
  EXPECT_EQ(r.err.find("mc_i_level"), std::string::npos) << "INAV's default 15 is kept";
  EXPECT_EQ(processesLeft(bin), 0);
}

class ManagedSitlRefusals : public ::testing::Test {
 protected:
  void SetUp() override { (void)nptest::takeSitlBinary("NEATPILOT_INAV_SITL"); }
};

TEST_F(ManagedSitlRefusals, AMissingBinaryIsBadInput) {
  const auto r = nptest::runProcess({NEATPILOT_EXE, "fly", "--fc", "inav-sitl", "--sitl-binary",
                                     "/nonexistent/SITL.elf", "--props-off"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not an executable file"), std::string::npos) << r.err;
}

TEST_F(ManagedSitlRefusals, ABusyPortIsRefusedWithItsHolder) {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(s, 0);
  const int one = 1;
  ::setsockopt(s, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(5760);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(s);
    GTEST_SKIP() << "TCP 5760 is in use on this machine";
  }
  ASSERT_EQ(::listen(s, 1), 0);
  const auto r = nptest::runProcess(
      {NEATPILOT_EXE, "fly", "--fc", "inav-sitl", "--sitl-binary", "/bin/true", "--props-off"});
  ::close(s);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("5760"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("pid " + std::to_string(::getpid())), std::string::npos) << r.err;
}

// the log named on error outlives the next run, which removes the directories of killed runs
TEST_F(ManagedSitlRefusals, ABinaryThatEndsAtOnceIsNamedWithItsLog) {
  const auto fly = [] {
    const auto r = nptest::runProcess(
        {NEATPILOT_EXE, "fly", "--fc", "inav-sitl", "--sitl-binary", "/bin/false", "--props-off"});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("ended (status 1) before it opened its ports"), std::string::npos)
        << r.err;
    const std::string named = "its log ", file = "sitl.log";
    const auto at = r.err.find(named), end = r.err.find(file, at);
    EXPECT_NE(end, std::string::npos) << r.err;
    if (end == std::string::npos) return fs::path();
    return fs::path(r.err.substr(at + named.size(), end + file.size() - at - named.size()));
  };
  const auto first = fly();
  EXPECT_TRUE(fs::exists(first)) << first;
  const auto second = fly();
  EXPECT_TRUE(fs::exists(first)) << "the second run removed the first run's log " << first;
  for (const auto& log : {first, second}) {
    if (!log.empty()) fs::remove_all(log.parent_path());
  }
}

TEST_F(ManagedSitlRefusals, ASitlThatIsNotRunningSaysHowToStartOne) {
  if (!nptest::waitForTcpPort(5760, 0.05)) {
    const auto r = nptest::runProcess({NEATPILOT_EXE, "fc-info", "--fc", "inav-sitl"}, 60);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("--sitl-binary"), std::string::npos) << r.err;
  }
  // a SITL elsewhere is the user's to start: sitl.binary with a host is refused
  const auto r = nptest::runProcess(
      {NEATPILOT_EXE, "fly", "--fc", "betaflight-sitl:10.0.0.2", "--sitl-binary", "/bin/true"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("on this host only"), std::string::npos) << r.err;
  EXPECT_EQ(sitlDirectories(), 0);
}

// a Betaflight SITL whose gyro loop never runs (a stand-in that reports what such a SITL
// reports: cycle time 0, BOOT_GRACE_TIME for good) is started again three times, then refused
// with the reason; nothing is left running
TEST_F(ManagedSitlRefusals, ABetaflightSitlWhoseGyroLoopNeverRunsIsStartedAgainThenRefused) {
  if (nptest::waitForTcpPort(5761, 0.05)) GTEST_SKIP() << "TCP 5761 is in use on this machine";
  const auto r = nptest::runProcess({NEATPILOT_EXE, "fly", "--fc", "betaflight-sitl",
                                     "--sitl-binary", FAKE_BETAFLIGHT_SITL, "--json"},
                                    180);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("gyro and PID loop has not run since it started (nor after 3 restarts)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["end"], "error") << r.out;
  // the SITL's log, kept and named on error, shows four launches
  const std::string named = "the SITL's log: ";
  const auto at = r.err.find(named);
  ASSERT_NE(at, std::string::npos) << r.err;
  const auto log_path = r.err.substr(at + named.size(), r.err.find('\n', at) - at - named.size());
  std::ifstream log(log_path);
  int launches = 0;
  for (std::string line; std::getline(log, line);) launches += line == "fake SITL started";
  EXPECT_EQ(launches, 4) << log_path;
  EXPECT_EQ(processesLeft(FAKE_BETAFLIGHT_SITL), 0);
  fs::remove_all(fs::path(log_path).parent_path());
}

// a SITL that takes no MSP connection is started again like one whose gyro loop never ran
// (here the stand-in's first launch is deaf, the next three as above)
TEST_F(ManagedSitlRefusals, ABetaflightSitlThatTakesNoConnectionIsStartedAgain) {
  if (nptest::waitForTcpPort(5761, 0.05)) GTEST_SKIP() << "TCP 5761 is in use on this machine";
  ::setenv("FAKE_SITL_DEAF_FIRST_LAUNCH", "1", 1);
  const auto r = nptest::runProcess({NEATPILOT_EXE, "fly", "--fc", "betaflight-sitl",
                                     "--sitl-binary", FAKE_BETAFLIGHT_SITL, "--json"},
                                    240);
  ::unsetenv("FAKE_SITL_DEAF_FIRST_LAUNCH");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("did not answer MSP in time; starting it again"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("gyro and PID loop has not run since it started (nor after 3 restarts)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(processesLeft(FAKE_BETAFLIGHT_SITL), 0);
  const std::string named = "the SITL's log: ";
  const auto at = r.err.find(named);
  ASSERT_NE(at, std::string::npos) << r.err;
  fs::remove_all(fs::path(r.err.substr(at + named.size(), r.err.find('\n', at) - at - named.size()))
                     .parent_path());
}

}  // namespace
