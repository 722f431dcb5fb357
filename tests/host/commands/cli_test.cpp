// Runs the neatpilot executable the way a user does and checks what it prints and returns.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "neatpilot/msp/transport/serial_transport.hpp"
#include "replay_fc.hpp"
#include "run_process.hpp"

namespace {

using nptest::runProcess;

nptest::ProcessResult neatpilot(std::vector<std::string> args) {
  args.insert(args.begin(), NEATPILOT_EXE);
  return runProcess(args);
}

std::size_t lines(const std::string& s) {
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

void expectSitlIdentity(const nlohmann::json& j) {
  EXPECT_EQ(j["variant"], "BTFL");
  EXPECT_EQ(j["firmware"], "Betaflight");
  EXPECT_EQ(j["version"], "2026.12.0-alpha");
  EXPECT_EQ(j["api_version"], "1.49");
  EXPECT_EQ(j["target"], "SITL");
  EXPECT_EQ(j["sensors"], (nlohmann::json{"ACC", "BARO", "MAG", "GPS", "GYRO"}));
  EXPECT_TRUE(j["arming_disable_flags"].empty());
  EXPECT_FALSE(j["armed"].get<bool>());
  EXPECT_FALSE(j["hitl_capable"].get<bool>());
  EXPECT_NE(j["hitl_note"].get<std::string>().find("betaflight-sitl"), std::string::npos);
  EXPECT_GE(j["link"]["replies"].get<int>(), 6);
  EXPECT_EQ(j["link"]["timeouts"], 0);
}

TEST(Cli, FcInfoOverTcpAgainstReplayedSitl) {
  auto server = nptest::ReplayServer::tcp();
  const auto r = neatpilot({"fc-info", "--fc", server->address(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expectSitlIdentity(nlohmann::json::parse(r.out));
  EXPECT_EQ(server->fc().noise_bytes, 0u);
}

TEST(Cli, FcInfoOverSerialPtyAgainstReplayedSitl) {
  auto server = nptest::ReplayServer::pty();
  const auto r = neatpilot({"fc-info", "--fc", server->address(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expectSitlIdentity(nlohmann::json::parse(r.out));
  EXPECT_EQ(server->fc().noise_bytes, 0u);  // nothing but MSP frames reached the "FC"
}

TEST(Cli, FcInfoTextNamesTheFindings) {
  auto server = nptest::ReplayServer::tcp();
  const auto r = neatpilot({"fc-info", "--fc", server->address()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Betaflight 2026.12.0-alpha"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("arming blocked no (ready to arm)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("round trip"), std::string::npos) << r.out;
}

TEST(Cli, SilentFcIsAOneLineError) {
  auto server = nptest::ReplayServer::tcp();
  server->fc().silent = true;
  const auto r = neatpilot({"fc-info", "--fc", server->address(), "--set", "msp.timeout_ms=40",
                            "--set", "msp.retries=1"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("no reply to MSP_API_VERSION"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("2 attempts"), std::string::npos) << r.err;
}

// a TCP peer on a free local port that accepts one connection and then sends junk without a
// pause (or, quiet, sends nothing at all): never a reply
class JunkPeer {
 public:
  explicit JunkPeer(bool flood) {
    listener_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    ok_ = listener_ >= 0 && ::bind(listener_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
          ::listen(listener_, 1) == 0;
    socklen_t len = sizeof a;
    ::getsockname(listener_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this, flood] {
      const int c = ::accept(listener_, nullptr, nullptr);
      if (c < 0) return;
      accepted_.store(true);
      std::vector<std::uint8_t> junk(65536, 0x55);
      while (!stop_.load()) {
        if (!flood) {
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
        } else if (::send(c, junk.data(), junk.size(), MSG_NOSIGNAL) < 0) {
          break;
        }
      }
      ::close(c);
    });
  }
  ~JunkPeer() {
    stop_.store(true);
    ::shutdown(listener_, SHUT_RDWR);
    ::close(listener_);
    thread_.join();
  }
  bool ok() const { return ok_; }
  std::string address() const { return "tcp:127.0.0.1:" + std::to_string(port_); }
  /// Whether a client connected within `limit_s`.
  bool waitForClient(double limit_s) const {
    for (int i = 0; i < static_cast<int>(limit_s / 0.01) && !accepted_.load(); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return accepted_.load();
  }

 private:
  int listener_ = -1;
  int port_ = 0;
  bool ok_ = false;
  std::atomic<bool> stop_{false};
  std::atomic<bool> accepted_{false};
  std::thread thread_;
};

// a peer that never stops sending (junk, never a reply) cannot hold a request open: fc-info
// gives up within its reply timeouts
TEST(Cli, APeerThatNeverStopsSendingTimesOut) {
  JunkPeer peer(true);
  ASSERT_TRUE(peer.ok());
  // (a hang would end in the helper's kill, not in exit 1 with "no reply")
  const auto r = neatpilot(
      {"fc-info", "--fc", peer.address(), "--set", "msp.timeout_ms=100", "--set", "msp.retries=1"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("no reply"), std::string::npos) << r.err;
  // a socket has no baud rate; a busy one may have another client
  EXPECT_EQ(r.err.find("baud"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no other client"), std::string::npos) << r.err;
}

// Ctrl-C does not wait out a long reply timeout, whether the peer floods or stays silent: the
// process ends interrupted long before its first reply could time out
TEST(Cli, CtrlCEndsAWaitForAReplyBeforeItTimesOut) {
  const auto log = (std::filesystem::temp_directory_path() /
                    ("neatpilot_ctrl_c_" + std::to_string(::getpid()) + ".log"))
                       .string();
  for (const bool flood : {true, false}) {
    for (const char* command : {"fc-info", "fly"}) {
      SCOPED_TRACE(std::string(command) + (flood ? " against a flood" : " against silence"));
      JunkPeer peer(flood);
      ASSERT_TRUE(peer.ok());
      nptest::BackgroundProcess p({NEATPILOT_EXE, command, "--fc", peer.address(), "--set",
                                   "msp.timeout_ms=10000", "--set", "msp.retries=3"},
                                  ".", log);
      ASSERT_TRUE(peer.waitForClient(30)) << "the command never connected";
      ASSERT_TRUE(p.running());
      p.signal(SIGINT);
      EXPECT_EQ(p.waitExit(5), 130) << "not ended within half its first reply's time-out";
    }
  }
  std::filesystem::remove(log);
}

TEST(Cli, MissingPortsAndRefusedConnections) {
  auto r = neatpilot({"fc-info", "--fc", "serial:/dev/ttyNEATPILOT-missing"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("no such port"), std::string::npos) << r.err;
  r = neatpilot({"fc-info", "--fc", "tcp:127.0.0.1:1"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("cannot connect"), std::string::npos) << r.err;
}

TEST(Cli, BusyPortIsNamed) {
  auto server = nptest::ReplayServer::pty();
  const auto path = server->address().substr(7);
  // hold the port the way another program would
  const auto held = std::make_unique<msp::SerialTransport>(path);
  const auto r = neatpilot({"fc-info", "--fc", server->address()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("busy"), std::string::npos) << r.err;
}

TEST(Cli, BadInputExitsWithTwo) {
  EXPECT_EQ(neatpilot({"fc-info", "--fc", "usb0"}).exit_code, 2);
  EXPECT_EQ(neatpilot({"fc-info"}).exit_code, 2);
  EXPECT_EQ(neatpilot({"fc-info", "--fc", "loopback"}).exit_code, 2);
  const auto bad_set =
      neatpilot({"fc-info", "--fc", "tcp:127.0.0.1:1", "--set", "msp.timeout_ms=fast"});
  EXPECT_EQ(bad_set.exit_code, 2);
  EXPECT_NE(bad_set.err.find("msp.timeout_ms"), std::string::npos);
  EXPECT_EQ(neatpilot({"fc-info", "--no-such-flag"}).exit_code, 2);
  EXPECT_EQ(neatpilot({"fly-to-the-moon"}).exit_code, 2);
  EXPECT_EQ(neatpilot({}).exit_code, 2);
  EXPECT_EQ(neatpilot({"bench", "--log-level", "loud"}).exit_code, 2);
}

// a number outside its range is refused with the option's name, never replaced by a default
TEST(Cli, OutOfRangeNumbersAreRefusedNotReplaced) {
  const std::vector<std::vector<std::string>> bad{
      {"fly", "--duration", "-5"},
      {"fly", "--duration", "0"},
      {"fly", "--duration", "nan"},
      {"fly", "--seed", "-1"},
      {"train", "--out", "x", "--generations", "0"},
      {"train", "--out", "x", "--seed", "-1"},
      {"train", "--out", "x", "--threads", "0"},
      {"evaluate", "--pilot", "baseline", "--threads", "0"}};
  for (const auto& args : bad) {
    const auto r = neatpilot(args);
    EXPECT_EQ(r.exit_code, 2) << args[0] << " " << args[args.size() - 2] << " " << args.back();
    EXPECT_NE(r.err.find(args[args.size() - 2]), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists("x"));
  const auto bench = neatpilot({"bench", "--only", "msp,bogus"});
  EXPECT_EQ(bench.exit_code, 2);
  EXPECT_NE(bench.err.find("bogus"), std::string::npos) << bench.err;
  for (const char* ranks : {"2,1", "2,4", "1,x", "1,,2"}) {
    const auto r = neatpilot({"bench", "--only", "mpi", "--mpi-ranks", ranks});
    EXPECT_EQ(r.exit_code, 2) << ranks;
    EXPECT_NE(r.err.find("--mpi-ranks"), std::string::npos) << r.err;
  }
  const auto dir = neatpilot({"dump-config", "--config", NEATPILOT_SOURCE_DIR});
  EXPECT_EQ(dir.exit_code, 2);
  EXPECT_NE(dir.err.find("directory"), std::string::npos) << dir.err;
  EXPECT_EQ(neatpilot({"fly", "extra", "--duration", "1"}).exit_code, 2);
}

// a pilot file that is missing or a directory is bad input, named
TEST(Cli, AMissingPilotFileIsBadInput) {
  auto r = neatpilot({"fly", "--pilot", "genome:/nonexistent/champion.json", "--duration", "1"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/champion.json"), std::string::npos) << r.err;
  r = neatpilot(
      {"fly", "--pilot", std::string("genome:") + NEATPILOT_SOURCE_DIR, "--duration", "1"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("directory"), std::string::npos) << r.err;
}

TEST(Cli, EverySubcommandHasHelp) {
  for (const char* sub : {"fc-info", "ports", "bench", "dump-config"}) {
    const auto r = neatpilot({sub, "--help"});
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.out.find("--config"), std::string::npos) << sub;
    EXPECT_NE(r.out.find("--json"), std::string::npos) << sub;
  }
  EXPECT_EQ(neatpilot({"--help"}).exit_code, 0);
}

TEST(Cli, PortsProbeFindsTheFcOnAPty) {
  auto server = nptest::ReplayServer::pty();
  const auto path = server->address().substr(7);
  const auto r = neatpilot({"ports", "--probe", "--port", path, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  bool found = false;
  for (const auto& p : j["ports"]) {
    if (p["path"] != path) continue;
    found = true;
    EXPECT_EQ(p["probe"], "BTFL");
    EXPECT_TRUE(p["msp_fc"].get<bool>());
  }
  EXPECT_TRUE(found) << r.out;
  EXPECT_EQ(server->fc().requests_seen, 1);
  EXPECT_EQ(server->fc().noise_bytes, 0u);
}

TEST(Cli, DumpConfigMatchesTheShippedDefaults) {
  const auto r = neatpilot({"dump-config"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(std::string(NEATPILOT_TESTDATA_DIR) + "/../../configs/defaults.ini");
  std::stringstream shipped;
  shipped << in.rdbuf();
  EXPECT_EQ(r.out, shipped.str()) << "configs/defaults.ini is stale: regenerate it with "
                                     "`neatpilot dump-config > configs/defaults.ini`";
}

// what a terminal would act on never reaches it raw: a setting refuses control characters, and
// an error that quotes a file name escapes them
TEST(Cli, TerminalEscapesArePrintedEscaped) {
  auto r = neatpilot({"dump-config", "--set", "airframe.name=x\x1b[2Jy"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("control characters"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos);
  r = neatpilot({"fly", "--config", "/nonexistent/\x1b]0;owned\x07.ini"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("\\x1b]0;owned\\x07"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos);
  EXPECT_EQ(r.err.find('\x07'), std::string::npos);
}

// 0 done, 1 the run failed at run time, 2 bad usage or input, 130 interrupted: the same rule in
// every subcommand
TEST(Cli, ExitCodesFollowOneRule) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("neatpilot_exit_codes_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto file = (dir / "a_file").string();
  std::ofstream(file) << "not a directory\n";
  std::ofstream(dir / "bad.csv") << "time_s,x_m,y_m,z_m,vx\nnot-a-number,0,0,0,0\n";
  const auto run = (dir / "run").string();
  ASSERT_EQ(neatpilot({"train", "--out", run, "--generations", "1", "--set",
                       "neat.population_size=6", "--set", "scenario.duration_s=1"})
                .exit_code,
            0);
  struct Case {
    std::vector<std::string> args;
    int code;
    const char* says;
  };
  const std::vector<Case> cases{
      {{"train", "--out", file, "--generations", "1"}, 2, "is a file"},
      {{"fly", "--duration", "0.5"}, 2, "at least 1"},
      {{"firmware", "patch", "--tree", (dir / "none").string(), "--firmware", "inav"},
       2,
       "not a directory"},
      {{"report", run, "--telemetry", (dir / "bad.csv").string(), "-o", (dir / "r.html").string()},
       2,
       "not a number"},
  };
  for (const auto& c : cases) {
    const auto r = neatpilot(c.args);
    EXPECT_EQ(r.exit_code, c.code) << c.args[0] << " " << c.args[1] << ": " << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
  }
  // a port another program holds is the world's doing
  const int holder = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(holder, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(holder, 1), 0);
  socklen_t len = sizeof a;
  ::getsockname(holder, reinterpret_cast<sockaddr*>(&a), &len);
  const auto busy = neatpilot({"serve", run, "--port", std::to_string(ntohs(a.sin_port))});
  EXPECT_EQ(busy.exit_code, 1) << busy.err;
  EXPECT_NE(busy.err.find("cannot listen"), std::string::npos) << busy.err;
  ::close(holder);
  // a device stopped with Ctrl-C says it was interrupted
  const auto vfc_log = (dir / "vfc.log").string();
  nptest::BackgroundProcess vfc({NEATPILOT_EXE, "vfc", "--pty"}, dir.string(), vfc_log);
  // serving: its pty path is printed once the device is up (a minute: a loaded machine is slow)
  ASSERT_TRUE(nptest::waitForFileText(vfc_log, "/dev/pts/", 60));
  vfc.signal(SIGINT);
  EXPECT_EQ(vfc.waitExit(10), 130);
  std::filesystem::remove_all(dir);
}

// small things a user meets: each said plainly instead of done silently or printed oddly
TEST(Cli, SmallInputsGetPlainAnswers) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("neatpilot_small_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // a number far out of range is quoted short
  auto r = neatpilot({"fly", "--duration", "1e308"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("1e+308"), std::string::npos) << r.err;
  EXPECT_LT(r.err.size(), 400u) << r.err;
  // a key set twice in one file is refused with both lines; a byte-order mark is no error
  const auto twice = (dir / "twice.ini").string();
  std::ofstream(twice) << "\xEF\xBB\xBF[fc]\nangle_limit_deg = 20\n\nangle_limit_deg = 30\n";
  r = neatpilot({"dump-config", "--config", twice});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("twice.ini:4: fc.angle_limit_deg is set again (first on line 2)"),
            std::string::npos)
      << r.err;
  const auto bom = (dir / "bom.ini").string();
  std::ofstream(bom) << "\xEF\xBB\xBF[fc]\nangle_limit_deg = 25\n";
  r = neatpilot({"dump-config", "--config", bom});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("angle_limit_deg = 25"), std::string::npos);
  // a waypoint no flight inside the box could reach
  r = neatpilot({"fly", "--set", "task.kind=waypoints", "--set", "waypoints.course=1e308 0 1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("outside the bounds box"), std::string::npos) << r.err;
  // --resume with fewer generations than are done
  const auto run = (dir / "run").string();
  ASSERT_EQ(neatpilot({"train", "--out", run, "--generations", "2", "--set",
                       "neat.population_size=6", "--set", "scenario.duration_s=1"})
                .exit_code,
            0);
  r = neatpilot({"train", "--resume", run, "--generations", "1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("has done 2 generations already"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

// interrupted before its first generation ends, a run has no champion to name
TEST(Cli, AnInterruptedRunBeforeItsFirstGenerationNamesNoChampion) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("neatpilot_early_stop_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto log = (dir / "train.log").string();
  {
    // 200 genomes of 45 s episodes on one thread: the first generation takes many seconds
    nptest::BackgroundProcess train({NEATPILOT_EXE, "train", "--out", (dir / "run").string(),
                                     "--threads", "1", "--set", "neat.population_size=200"},
                                    dir.string(), log);
    // interrupted once it is training, however long a loaded machine takes to get there
    ASSERT_TRUE(nptest::waitForFileText(log, "train: ", 60));
    train.signal(SIGINT);
    EXPECT_EQ(train.waitExit(60), 130);
  }
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("champion   none yet"), std::string::npos) << text.str();
  EXPECT_EQ(text.str().find("generation -1"), std::string::npos) << text.str();
  std::filesystem::remove_all(dir);
}

// a device that never ends (or a huge file given by mistake) is refused after a bound, named
TEST(Cli, InputFilesAreReadUpToABound) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"fly", "--config", "/dev/zero", "--duration", "1"},
        std::vector<std::string>{"fly", "--pilot", "genome:/dev/zero", "--duration", "1"},
        std::vector<std::string>{"dump-config", "--config", "/dev/zero"}}) {
    const auto r = neatpilot(args);
    EXPECT_EQ(r.exit_code, 2) << args[1] << " " << args[2] << ": " << r.err;
    EXPECT_NE(r.err.find("/dev/zero: larger than"), std::string::npos) << r.err;
  }
}

// a thread or a build job per request would exhaust the machine's process limit and memory
TEST(Cli, ThreadsEpisodesAndJobsAreBounded) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"train", "--threads", "100000", "--generations", "1"},
        std::vector<std::string>{"evaluate", "--pilot", "baseline", "--threads", "100000"},
        std::vector<std::string>{"evaluate", "--pilot", "baseline", "--episodes", "1000000"},
        std::vector<std::string>{"firmware", "build", "--tree", "/nonexistent", "--firmware",
                                 "inav", "--jobs", "100000"}}) {
    const auto r = neatpilot(args);
    EXPECT_EQ(r.exit_code, 2) << args[0] << " " << args[2] << ": " << r.err;
    EXPECT_NE(r.err.find("must be 1"), std::string::npos) << r.err;
  }
}

// the lock file gets the PID written into it: a link there would overwrite its target
TEST(Cli, TrainRefusesALockThatIsALink) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("neatpilot_lock_link_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "run");
  const auto target = dir / "precious.txt";
  std::ofstream(target) << "keep me\n";
  std::filesystem::create_symlink(target, dir / "run" / "lock");
  const auto r = neatpilot({"train", "--out", (dir / "run").string(), "--generations", "1", "--set",
                            "neat.population_size=6", "--set", "scenario.duration_s=1"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("is a symbolic link"), std::string::npos) << r.err;
  std::ifstream in(target);
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text, "keep me");
  std::filesystem::remove_all(dir);
}

TEST(Cli, TheSettingsReferenceMatchesTheTable) {
  const auto r = neatpilot({"dump-config", "--markdown"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("| `angle_limit_deg` |"), std::string::npos);
  std::ifstream in(std::string(NEATPILOT_TESTDATA_DIR) + "/../../docs/settings.md");
  std::stringstream shipped;
  shipped << in.rdbuf();
  EXPECT_EQ(r.out, shipped.str()) << "docs/settings.md is stale: regenerate it with "
                                     "`neatpilot dump-config --markdown > docs/settings.md`";
}

TEST(Cli, DumpConfigAppliesOverrides) {
  const auto r = neatpilot({"dump-config", "--set", "msp.retries=7"});
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("retries = 7"), std::string::npos);
}

TEST(Cli, BenchPrintsTheMspFigures) {
  const auto r = neatpilot({"bench", "--quick", "--only", "msp", "--set", "bench.msp_frames=20000",
                            "--log-level", "warn"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["msp_decode_ns"].get<double>(), 0.0);
  EXPECT_GT(j["msp_encode_frames_per_s"].get<double>(), 0.0);
  EXPECT_LE(j["msp_frame_decode_ns"].get<double>(), j["msp_decode_ns"].get<double>() * 1.5);
  EXPECT_TRUE(j["machine"].contains("cpu"));
}

}  // namespace

TEST(Cli, FirmwareRefusesWhatItCannotBuildWithTheReason) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("neatpilot_fwcli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto r = neatpilot({"firmware", "build", "--firmware", "betaflight"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--tree"), std::string::npos) << r.err;
  r = neatpilot({"firmware", "build", "--tree", dir.string(), "--firmware", "px4"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("betaflight or inav"), std::string::npos) << r.err;
  r = neatpilot({"firmware", "flash", "--tree", dir.string(), "--firmware", "inav"});
  EXPECT_EQ(r.exit_code, 2);
  // a directory that is no git checkout: nothing can revert an edit there
  r = neatpilot({"firmware", "revert", "--tree", dir.string(), "--firmware", "inav"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("not a git checkout"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

namespace {

TEST(Cli, VersionNamesTheReleaseTheCommitAndTheBuild) {
  const auto r = nptest::runProcess({NEATPILOT_EXE, "--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out.rfind("neatpilot 0.", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("commit "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" build)"), std::string::npos) << r.out;
}

}  // namespace

namespace {

TEST(Cli, AMistypedFlagNamesTheNearestOne) {
  const auto r = nptest::runProcess({NEATPILOT_EXE, "fly", "--duraton", "1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("did you mean --duration?"), std::string::npos) << r.err;
}

}  // namespace

namespace {

TEST(Cli, DumpConfigJsonGivesEveryKeyWithItsValueAndSpec) {
  const auto r = nptest::runProcess(
      {NEATPILOT_EXE, "dump-config", "--json", "--set", "fc.angle_limit_deg=20"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& a = j.at("fc.angle_limit_deg");
  EXPECT_EQ(a["value"], "20");
  EXPECT_EQ(a["default"], "60");
  EXPECT_EQ(a["type"], "number");
  EXPECT_EQ(a["unit"], "deg");
  EXPECT_EQ(j.at("task.kind")["type"], "string");
  EXPECT_GT(j.size(), 150u);
}

}  // namespace

namespace {

// a script that asks for JSON gets JSON on every ending: an error is one object with the exit code
TEST(Cli, AJsonRunPrintsJsonWhenItFails) {
  const auto r = nptest::runProcess(
      {NEATPILOT_EXE, "fly", "--fc", "tcp:127.0.0.1:1", "--json", "--props-off"});
  EXPECT_EQ(r.exit_code, 1);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["end"], "error");
  EXPECT_EQ(j["exit_code"], 1);
  EXPECT_NE(j["error"].get<std::string>().find("127.0.0.1:1"), std::string::npos) << r.out;
  const auto bad = nptest::runProcess({NEATPILOT_EXE, "fly", "--set", "fc.nope=1", "--json"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(nlohmann::json::parse(bad.out)["exit_code"], 2);
}

}  // namespace
