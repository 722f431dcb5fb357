// `neatpilot fc-response` on the loopback: the programme flies to the end, every axis has its
// steps and bands, the virtual FC answers as an angle-mode loop does (unity gain and small lag
// at low frequency, more lag higher up), and the same seed gives the same figures.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include <nlohmann/json.hpp>

#include "run_process.hpp"

namespace {

nptest::ProcessResult fcResponse(std::vector<std::string> args) {
  args.insert(args.begin(), {NEATPILOT_EXE, "fc-response"});
  return nptest::runProcess(args, 300);
}

TEST(FcResponse, TheVirtualFcAnswersLikeAnAngleModeLoop) {
  const auto r = fcResponse({"--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mode"], "angle");
  for (const char* axis : {"roll", "pitch", "yaw"}) {
    SCOPED_TRACE(axis);
    const auto& a = j["axes"][axis];
    ASSERT_EQ(a["steps"].size(), 4u);
    const auto& step = a["step"];
    EXPECT_GT(step["delay_ms"].get<double>(), 0.0);
    EXPECT_GT(step["rise_ms"].get<double>(), 5.0);
    EXPECT_LT(step["rise_ms"].get<double>(), 1000.0);
    const auto& bands = a["frequency_response"];
    ASSERT_EQ(bands.size(), 14u);
    // the lowest band: the loop reaches its setpoint; higher up it lags more and more
    EXPECT_NEAR(bands[0]["gain_db"].get<double>(), 0.0, 3.0);
    EXPECT_GT(bands[0]["phase_deg"].get<double>(), -60.0);
    EXPECT_LT(bands[11]["phase_deg"].get<double>(), bands[0]["phase_deg"].get<double>() - 20.0);
    EXPECT_LT(bands[11]["gain_db"].get<double>(), bands[0]["gain_db"].get<double>() - 10.0);
    for (const auto& b : bands) {
      const double hz = b["hz"].get<double>();
      if (hz <= 4.0) {
        EXPECT_GT(b["coherence"].get<double>(), 0.9) << hz << " Hz";
      }
    }
  }
  // roll and pitch: angle mode's tilt loop; a 4 and 8 degree step settle within the hold, and
  // the steps' mean trace (report's overlay) starts at rest and reaches the setpoint (the true
  // tilt goes on beyond it while the hold lasts: the estimator's accelerometer correction reads
  // the quad's sideways acceleration as less tilt)
  for (const char* axis : {"roll", "pitch"}) {
    const auto& a = j["axes"][axis];
    EXPECT_LT(a["step"]["settle_ms"].get<double>(), 1000.0) << axis;
    EXPECT_DOUBLE_EQ(a["step_response"]["dt_ms"].get<double>(), 1.0);
    const auto trace = a["step_response"]["normalised"].get<std::vector<double>>();
    ASSERT_GT(trace.size(), 900u) << axis;
    EXPECT_NEAR(trace.front(), 0.0, 0.05) << axis;
    EXPECT_GT(trace.back(), 0.9) << axis;
    EXPECT_LT(trace.back(), 3.0) << axis;
  }
}

// Angle mode's stick feedforward (fc.level_f, Betaflight 4.5 on) speeds the tilt step at the
// price of overshoot; without it the level loop alone is a lag of about 0.2 s (level_p 50)
TEST(FcResponse, AngleModesStickFeedforwardSpeedsTheStep) {
  const auto with = fcResponse({"--json", "--axes", "roll"});
  const auto without = fcResponse({"--json", "--axes", "roll", "--set", "fc.level_f=0"});
  ASSERT_EQ(with.exit_code, 0) << with.err;
  ASSERT_EQ(without.exit_code, 0) << without.err;
  const auto a = nlohmann::json::parse(with.out)["axes"]["roll"]["step"];
  const auto b = nlohmann::json::parse(without.out)["axes"]["roll"]["step"];
  EXPECT_GT(b["rise_ms"].get<double>(), 300.0);
  EXPECT_LT(b["overshoot_pct"].get<double>(), 10.0);
  EXPECT_LT(a["rise_ms"].get<double>(), 0.5 * b["rise_ms"].get<double>());
  EXPECT_GT(a["overshoot_pct"].get<double>(), b["overshoot_pct"].get<double>() + 10.0);
}

// fc.model = inav: INAV's level loop (20 / 6.56 deg/s per degree, a 15 Hz PT1, no stick
// feedforward) is a slower lag than Betaflight's, with hardly any overshoot; the programme's
// sticks go through INAV's curve, so the low band still reaches its setpoint's gain
TEST(FcResponse, TheInavModelAnswersWithInavsLevelLoop) {
  const auto r = fcResponse({"--json", "--axes", "roll", "--set", "fc.model=inav"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto roll = nlohmann::json::parse(r.out)["axes"]["roll"];
  // a first-order lag of 1 / 3.05 s: 10 to 90 % of the hold's end in about 0.57 s
  EXPECT_GT(roll["step"]["rise_ms"].get<double>(), 500.0);
  EXPECT_LT(roll["step"]["rise_ms"].get<double>(), 650.0);
  EXPECT_LT(roll["step"]["overshoot_pct"].get<double>(), 10.0);
  EXPECT_NEAR(roll["frequency_response"][0]["gain_db"].get<double>(), 0.0, 3.0);
  const auto bad = fcResponse({"--set", "fc.model=ardupilot"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("fc.model"), std::string::npos) << bad.err;
}

// the throttle: the stick's share to the motors' mean, the FC's own path; steps from the hover's
// throttle where they begin. Betaflight's map (above min_check to full, then over the motors'
// range above the idle) has a slope of 0.945 / 0.95, about 0 dB; its throttle boost adds half
// the throttle's high-pass at 15 Hz, 1 + 0.5 s / (s + 2 pi 15), which lifts the gain above 5 Hz,
// after RC smoothing: a PT3 at 0.375 of the RC rate (100 Hz here), each stage's cutoff raised
// 1.96 times so that the cascade is 3 dB down there
TEST(FcResponse, TheThrottlePathReachesTheMotorsAtItsMapsGain) {
  const auto r = fcResponse({"--json", "--axes", "throttle"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto t = nlohmann::json::parse(r.out)["axes"]["throttle"];
  EXPECT_EQ(t["unit"], "share");
  ASSERT_EQ(t["steps"].size(), 4u);
  for (const auto& step : t["steps"]) {
    SCOPED_TRACE(step.dump());
    EXPECT_LT(step["delay_ms"].get<double>(), 40.0);
    EXPECT_LT(step["rise_ms"].get<double>(), 100.0);
  }
  const double map_db = 20 * std::log10((1 - 0.055) / 0.95);
  const auto& bands = t["frequency_response"];
  ASSERT_EQ(bands.size(), 14u);
  for (const auto& band : bands) {
    SCOPED_TRACE(band.dump());
    const double hz = band["hz"].get<double>();
    const std::complex<double> s_over_wc(0, hz / 15.0), s_over_stage(0, hz / (37.5 * 1.9615));
    const auto h = (1.0 + 0.5 * s_over_wc / (1.0 + s_over_wc)) / std::pow(1.0 + s_over_stage, 3);
    EXPECT_NEAR(band["gain_db"].get<double>(), map_db + 20 * std::log10(std::abs(h)), 0.5);
    EXPECT_NEAR(band["phase_deg"].get<double>(), std::arg(h) * 180 / 3.141592653589793, 5.0);
    EXPECT_GT(band["coherence"].get<double>(), 0.95);
  }
  EXPECT_GT(bands[11]["gain_db"].get<double>(), map_db + 0.8);  // 10 Hz: the boost shows
  // the steps' trace: the motors move by the map's share of the stick's step and stay there
  const auto trace = t["step_response"]["normalised"].get<std::vector<double>>();
  ASSERT_GT(trace.size(), 250u);
  EXPECT_NEAR(trace.back(), (1 - 0.055) / 0.95, 0.05);
}

// Acro: roll and pitch steps are rates (20 and 40 deg/s, a quarter second each way) and the
// output is the body rate; the pilot levels the quad between the parts. Betaflight's rate loop
// (P, I, D, F on the stick's speed) follows a rate step within tens of milliseconds, far faster
// than angle mode's tilt, and at low frequency reaches its setpoint with hardly any lag (angle
// mode lags 20 degrees at 0.3 Hz); higher up it lags more and more.
TEST(FcResponse, AcroMeasuresTheRateLoop) {
  const auto acro = fcResponse({"--json", "--mode", "acro", "--axes", "roll,pitch"});
  const auto angle = fcResponse({"--json", "--axes", "roll"});
  ASSERT_EQ(acro.exit_code, 0) << acro.err;
  ASSERT_EQ(angle.exit_code, 0) << angle.err;
  const auto j = nlohmann::json::parse(acro.out);
  EXPECT_EQ(j["mode"], "acro");
  for (const char* axis : {"roll", "pitch"}) {
    SCOPED_TRACE(axis);
    const auto& a = j["axes"][axis];
    EXPECT_EQ(a["unit"], "deg/s");
    ASSERT_EQ(a["steps"].size(), 4u);
    EXPECT_EQ(a["steps"][0]["setpoint"], 20.0);
    EXPECT_EQ(a["steps"][3]["setpoint"], -40.0);
    const auto& step = a["step"];
    EXPECT_LT(step["rise_ms"].get<double>(), 80.0);
    EXPECT_LT(step["settle_ms"].get<double>(), 250.0);
    // the steps' mean trace ends at the setpoint: the rate loop's I term leaves no error
    const auto trace = a["step_response"]["normalised"].get<std::vector<double>>();
    ASSERT_GT(trace.size(), 200u);
    EXPECT_NEAR(trace.back(), 1.0, 0.1);
    const auto& bands = a["frequency_response"];
    ASSERT_EQ(bands.size(), 14u);
    for (const auto& b : bands) {
      const double hz = b["hz"].get<double>();
      if (hz > 5.0) continue;
      SCOPED_TRACE(b.dump());
      if (hz <= 1.0) {
        EXPECT_NEAR(b["gain_db"].get<double>(), 0.0, 1.0);
        EXPECT_GT(b["phase_deg"].get<double>(), -10.0);
      }
      EXPECT_GT(b["coherence"].get<double>(), 0.9);
    }
    EXPECT_LT(bands[11]["phase_deg"].get<double>(), bands[0]["phase_deg"].get<double>() - 20.0);
  }
  const double angle_rise = nlohmann::json::parse(angle.out)["axes"]["roll"]["step"]["rise_ms"];
  EXPECT_LT(j["axes"]["roll"]["step"]["rise_ms"].get<double>(), 0.5 * angle_rise);
}

TEST(FcResponse, TheSameSeedGivesTheSameFiguresAndOneAxisCanBeAsked) {
  const auto a = fcResponse({"--json", "--axes", "pitch", "--seed", "4"});
  const auto b = fcResponse({"--json", "--axes", "pitch", "--seed", "4"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  const auto j = nlohmann::json::parse(a.out);
  EXPECT_EQ(j["axes"].size(), 1u);
  EXPECT_TRUE(j["axes"].contains("pitch"));
}

TEST(FcResponse, RepeatPlaysEachAxisAgainAndMeasuresOverEveryPlay) {
  const auto once = fcResponse({"--json", "--axes", "pitch"});
  const auto twice = fcResponse({"--json", "--axes", "pitch", "--repeat", "2"});
  ASSERT_EQ(twice.exit_code, 0) << twice.err;
  const auto a = nlohmann::json::parse(once.out)["axes"]["pitch"];
  const auto b = nlohmann::json::parse(twice.out)["axes"]["pitch"];
  EXPECT_EQ(b["steps"].size(), 8u);
  ASSERT_EQ(b["frequency_response"].size(), a["frequency_response"].size());
  // the same loop, played twice with its own noise: the figures agree, the second play counts
  bool any_differs = false;
  for (std::size_t i = 0; i < a["frequency_response"].size(); ++i) {
    const auto& x = a["frequency_response"][i];
    const auto& y = b["frequency_response"][i];
    if (x["hz"].get<double>() > 5.0) continue;
    EXPECT_NEAR(x["gain_db"].get<double>(), y["gain_db"].get<double>(), 0.5) << x.dump();
    EXPECT_NEAR(x["phase_deg"].get<double>(), y["phase_deg"].get<double>(), 5.0) << x.dump();
    any_differs = any_differs || x["gain_db"] != y["gain_db"];
  }
  EXPECT_TRUE(any_differs);
  const auto bad = fcResponse({"--repeat", "0"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--repeat"), std::string::npos) << bad.err;
}

// Angle mode's stick feedforward reads the stick's speed from one RC frame to the next, over two
// frames when the last one repeated the one before: a step straight out of the baseline's moving
// stick got twice the kick of one from a resting stick, and half the steps overshot by 50 %
// instead of 10. The stick rests before each step, so steps of one size answer alike.
TEST(FcResponse, StepsOfOneSizeAnswerAlikeOnEveryPlay) {
  const auto r = fcResponse({"--json", "--axes", "roll,pitch", "--repeat", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* axis : {"roll", "pitch"}) {
    const auto& steps = j["axes"][axis]["steps"];
    ASSERT_EQ(steps.size(), 8u) << axis;
    for (std::size_t i = 0; i < 4; ++i) {
      const auto& a = steps[i];
      const auto& b = steps[i + 4];
      SCOPED_TRACE(std::string(axis) + " " + a.dump() + " " + b.dump());
      ASSERT_EQ(a["setpoint"], b["setpoint"]);
      EXPECT_NEAR(a["rise_ms"].get<double>(), b["rise_ms"].get<double>(), 20.0);
      EXPECT_NEAR(a["overshoot_pct"].get<double>(), b["overshoot_pct"].get<double>(), 12.0);
    }
  }
}

TEST(FcResponse, RefusesWhatItCannotMeasureWithTheReason) {
  auto r = fcResponse({"--axes", "roll,collective"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("'collective' is not one of roll, pitch, yaw, throttle"), std::string::npos)
      << r.err;
  r = fcResponse({"--mode", "horizon"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("'horizon' is neither angle nor acro"), std::string::npos) << r.err;
  r = fcResponse({"--axes", "roll,roll"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("given twice"), std::string::npos) << r.err;
}

}  // namespace
