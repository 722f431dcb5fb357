// fc-response on real firmware: the whole programme flies on Betaflight SITL and on INAV SITL,
// each started by neatpilot, and every axis reports its steps and bands. Only that: how
// coherent a real-time firmware's answer is depends on how busy the machine is (the figures
// of an idle machine are in docs/results). Runs when NEATPILOT_BETAFLIGHT_SITL /
// NEATPILOT_INAV_SITL name the binaries; about four and a half minutes each at 1x.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "run_process.hpp"
#include "sitl_binary.hpp"

namespace {

void measuresEveryAxis(const char* variable, const char* fc) {
  const auto binary = nptest::takeSitlBinary(variable);
  if (binary.empty()) GTEST_SKIP() << variable << " names no SITL binary";
  const auto r =
      nptest::runProcess({NEATPILOT_EXE, "fc-response", "--fc", fc, "--sitl-binary", binary,
                          "--axes", "roll,pitch,yaw,throttle", "--json", "--log-level", "warn"},
                         600);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* axis : {"roll", "pitch", "yaw", "throttle"}) {
    SCOPED_TRACE(axis);
    const auto& a = j["axes"][axis];
    // a step whose response never moved would have ended the command with an error
    ASSERT_EQ(a["steps"].size(), 4u);
    EXPECT_GT(a["step"]["rise_ms"].get<double>(), 0.0);
    const auto& bands = a["frequency_response"];
    ASSERT_EQ(bands.size(), 14u);
    for (const auto& b : bands) {
      EXPECT_TRUE(std::isfinite(b["gain_db"].get<double>())) << b["hz"].get<double>() << " Hz";
      EXPECT_GE(b["coherence"].get<double>(), 0.0);
      EXPECT_LE(b["coherence"].get<double>(), 1.0 + 1e-9);
    }
  }
}

// acro: the firmware holds rates. A step's rate is held to the hold's end (in angle mode the
// same sticks would ask for a tilt, and the rate would fall back to zero), and the FC says acro.
void holdsRatesInAcro(const char* variable, const char* fc) {
  const auto binary = nptest::takeSitlBinary(variable);
  if (binary.empty()) GTEST_SKIP() << variable << " names no SITL binary";
  const auto r = nptest::runProcess(
      {NEATPILOT_EXE, "fc-response", "--fc", fc, "--sitl-binary", binary, "--mode", "acro",
       "--axes", "roll,pitch", "--json", "--log-level", "warn"},
      600);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mode"], "acro");
  for (const char* axis : {"roll", "pitch"}) {
    SCOPED_TRACE(axis);
    const auto& a = j["axes"][axis];
    EXPECT_EQ(a["unit"], "deg/s");
    ASSERT_EQ(a["steps"].size(), 4u);
    const auto trace = a["step_response"]["normalised"].get<std::vector<double>>();
    ASSERT_GT(trace.size(), 100u);
    EXPECT_GT(trace.back(), 0.5);
    EXPECT_LT(trace.back(), 1.5);
  }
}

TEST(FcResponseSitl, BetaflightHoldsRatesInAcro) {
  holdsRatesInAcro("NEATPILOT_BETAFLIGHT_SITL", "betaflight-sitl");
}

TEST(FcResponseSitl, InavHoldsRatesInAcro) {
  holdsRatesInAcro("NEATPILOT_INAV_SITL", "inav-sitl");
}

TEST(FcResponseSitl, BetaflightAnswersOnEveryAxis) {
  measuresEveryAxis("NEATPILOT_BETAFLIGHT_SITL", "betaflight-sitl");
}

TEST(FcResponseSitl, InavAnswersOnEveryAxis) {
  measuresEveryAxis("NEATPILOT_INAV_SITL", "inav-sitl");
}

}  // namespace
