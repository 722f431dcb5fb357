// Runs the neatpilot executable the way a user does and checks what it prints and returns.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "neatpilot/msp/serial_transport.hpp"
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

TEST(Cli, DumpConfigAppliesOverrides) {
  const auto r = neatpilot({"dump-config", "--set", "msp.retries=7"});
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("retries = 7"), std::string::npos);
}

TEST(Cli, BenchPrintsTheMspFigures) {
  const auto r =
      neatpilot({"bench", "--quick", "--set", "bench.msp_frames=20000", "--log-level", "warn"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["msp_decode_ns"].get<double>(), 0.0);
  EXPECT_GT(j["msp_encode_frames_per_s"].get<double>(), 0.0);
  EXPECT_LE(j["msp_frame_decode_ns"].get<double>(), j["msp_decode_ns"].get<double>() * 1.5);
  EXPECT_TRUE(j["machine"].contains("cpu"));
}

}  // namespace
