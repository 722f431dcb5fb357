#include <gtest/gtest.h>

#include "neatpilot/host/fc/fc_address.hpp"

namespace {

using Kind = host::FcAddress::Kind;

TEST(FcAddress, ParsesEveryBackend) {
  EXPECT_EQ(host::parseFcAddress("loopback").kind, Kind::Loopback);
  const auto s = host::parseFcAddress("serial:/dev/ttyACM0");
  EXPECT_EQ(s.kind, Kind::Serial);
  EXPECT_EQ(s.path, "/dev/ttyACM0");
  const auto t = host::parseFcAddress("tcp:127.0.0.1:5761");
  EXPECT_EQ(t.kind, Kind::Tcp);
  EXPECT_EQ(t.host, "127.0.0.1");
  EXPECT_EQ(t.port, 5761);
  const auto b = host::parseFcAddress("betaflight-sitl");
  EXPECT_EQ(b.kind, Kind::BetaflightSitl);
  EXPECT_EQ(b.host, "127.0.0.1");
  EXPECT_EQ(b.port, host::kBetaflightSitlMspPort);
  EXPECT_EQ(host::parseFcAddress("betaflight-sitl:10.1.2.3").host, "10.1.2.3");
}

TEST(FcAddress, RejectsMalformedNames) {
  EXPECT_THROW(host::parseFcAddress("usb"), host::UsageError);
  EXPECT_THROW(host::parseFcAddress("serial:"), host::UsageError);
  EXPECT_THROW(host::parseFcAddress("tcp:localhost"), host::UsageError);
  EXPECT_THROW(host::parseFcAddress("tcp:localhost:99999"), host::UsageError);
  EXPECT_THROW(host::parseFcAddress("tcp:localhost:http"), host::UsageError);
  try {
    host::parseFcAddress("usb0");
    FAIL() << "an unknown backend must be refused";
  } catch (const host::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("serial:/dev/ttyACM0"), std::string::npos);
  }
}

TEST(FcAddress, ListsABenchOfSeveralFcs) {
  const auto bench =
      host::parseFcList("serial:/dev/ttyACM0,tcp:127.0.0.1:5762,betaflight-sitl:10.0.0.2");
  ASSERT_EQ(bench.size(), 3u);
  EXPECT_EQ(bench[0].path, "/dev/ttyACM0");
  EXPECT_EQ(bench[1].port, 5762);
  EXPECT_EQ(bench[2].kind, Kind::BetaflightSitl);
  EXPECT_EQ(bench[2].host, "10.0.0.2");
  ASSERT_EQ(host::parseFcList("loopback").size(), 1u);
}

TEST(FcAddress, RefusesABenchListItCannotFly) {
  auto refusal = [](const char* list) {
    try {
      host::parseFcList(list);
    } catch (const host::UsageError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal("serial:/dev/ttyACM0,serial:/dev/ttyACM0").find("listed twice"),
            std::string::npos);
  EXPECT_NE(refusal("loopback,serial:/dev/ttyACM0").find("loopback stands alone"),
            std::string::npos);
  EXPECT_NE(refusal("serial:/dev/ttyACM0,").find("empty entry"), std::string::npos);
  EXPECT_NE(refusal("serial:/dev/ttyACM0,usb1").find("unknown backend"), std::string::npos);
  // one FC where a command flies one: a list is refused, not taken as a strange path
  EXPECT_THROW(host::parseFcAddress("serial:/dev/ttyACM0,serial:/dev/ttyACM1"), host::UsageError);
}

// fc.model = auto: INAV's angle mode when a target is INAV SITL, Betaflight's otherwise; a
// definite model, from a file or a pilot's profile, is kept whatever the target
TEST(FcAddress, AutoFcModelFollowsTheTargetFirmware) {
  const auto modelFor = [](const std::string& model, const std::vector<std::string>& targets) {
    host::Config c;
    if (!model.empty()) c.set("fc.model", model, "test");
    std::vector<host::FcAddress> addresses;
    for (const auto& t : targets) addresses.push_back(host::parseFcAddress(t));
    host::resolveFcModel(c, addresses);
    return c.getString("fc.model");
  };
  EXPECT_EQ(host::Config().getString("fc.model"), "auto");
  EXPECT_EQ(modelFor("", {"loopback"}), "betaflight");
  EXPECT_EQ(modelFor("", {"inav-sitl"}), "inav");
  EXPECT_EQ(modelFor("", {"loopback", "inav-sitl:10.0.0.2"}), "inav");
  EXPECT_EQ(modelFor("", {"betaflight-sitl"}), "betaflight");
  EXPECT_EQ(modelFor("", {"serial:/dev/ttyACM0"}), "betaflight");
  EXPECT_EQ(modelFor("", {}), "betaflight");
  EXPECT_EQ(modelFor("betaflight", {"inav-sitl"}), "betaflight");
  EXPECT_EQ(modelFor("inav", {"loopback"}), "inav");
  host::Config c;
  EXPECT_THROW(c.set("fc.model", "ardupilot", "test"), host::ConfigError);
}

TEST(FcAddress, LoopbackHasNoMspPort) {
  EXPECT_THROW(host::openMspTransport(host::parseFcAddress("loopback"), host::FcSettings{}),
               host::UsageError);
}

}  // namespace
