// `neatpilot evaluate` as a user runs it: a robustness table over fresh episodes, the baseline
// pilot's reference row, sweeps, the same numbers for any thread count, and `fly` agreeing with
// each of its episodes.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "run_process.hpp"

namespace {

const std::string kGenome =
    std::string("genome:") + NEATPILOT_SOURCE_DIR + "/tests/testdata/genomes/hover_position.json";
const std::string kConfig =
    std::string(NEATPILOT_SOURCE_DIR) + "/configs/experiments/hover_position.ini";

nptest::ProcessResult evaluate(std::vector<std::string> extra) {
  std::vector<std::string> argv{NEATPILOT_EXE,           "evaluate", "--config", kConfig, "--set",
                                "scenario.duration_s=8", "--json"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return nptest::runProcess(argv, 240);
}

TEST(Evaluate, ATableOfFreshEpisodesWithTheBaselineBeside) {
  const auto r = evaluate({kGenome, "--episodes", "4", "--threads", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 2u);
  const auto& pilot = j["rows"][0];
  const auto& reference = j["rows"][1];
  EXPECT_EQ(pilot["pilot"], kGenome);
  EXPECT_EQ(reference["pilot"], "baseline");
  ASSERT_EQ(pilot["episodes"].size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(pilot["episodes"][i]["seed"], 101 + i);
  // the baseline flies ground truth: it completes and hovers every episode
  EXPECT_EQ(reference["completed"], 4);
  EXPECT_EQ(reference["succeeded"], 4);
  EXPECT_EQ(reference["fc_disarmed"], 0);
  // episodes differ (noise, biases), so the pilot's distances do too
  EXPECT_NE(pilot["episodes"][0]["mean_distance_m"], pilot["episodes"][1]["mean_distance_m"]);
  EXPECT_GE(pilot["max_distance_m"]["max"].get<double>(),
            pilot["mean_distance_m"]["max"].get<double>());

  // one thread gives the same table
  const auto one = evaluate({kGenome, "--episodes", "4", "--threads", "1"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(nlohmann::json::parse(one.out)["rows"], j["rows"]);

  // each row's episode is the episode `fly --seed` flies
  const auto fly =
      nptest::runProcess({NEATPILOT_EXE, "fly", "--config", kConfig, "--set",
                          "scenario.duration_s=8", "--pilot", kGenome, "--seed", "103", "--json"});
  ASSERT_EQ(fly.exit_code, 0) << fly.err;
  EXPECT_EQ(nlohmann::json::parse(fly.out)["fitness"]["total"], pilot["episodes"][2]["fitness"]);
}

TEST(Evaluate, SweepsGiveARowPerValue) {
  const auto r = evaluate({"--pilot", "baseline", "--episodes", "2", "--sweep",
                           "wind.gust_sigma_mps=0,2", "--sweep", "airframe.mass_kg=2.2"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = nlohmann::json::parse(r.out)["rows"];
  ASSERT_EQ(rows.size(), 3u);  // the baseline is its own reference
  EXPECT_EQ(rows[0]["variant"], "wind.gust_sigma_mps=0");
  EXPECT_EQ(rows[1]["variant"], "wind.gust_sigma_mps=2");
  EXPECT_EQ(rows[2]["variant"], "airframe.mass_kg=2.2");
  // gusts move the quad: the same seeds fly differently
  EXPECT_LT(rows[0]["mean_distance_m"]["p50"].get<double>(),
            rows[1]["mean_distance_m"]["p50"].get<double>());
}

TEST(Evaluate, RefusesBadInput) {
  for (const auto& bad : std::vector<std::vector<std::string>>{
           {"--pilot", "baseline", "--episodes", "0"},
           {"--pilot", "baseline", "--sweep", "wind.gust_sigma_mps"},
           {"--pilot", "baseline", "--sweep", "wind.no_such_key=1"},
           {"--pilot", "baseline", "--sweep", "wind.gust_sigma_mps=-3"},
           {"--pilot", "autopilot"},
           {}}) {
    const auto r = evaluate(bad);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_FALSE(r.err.empty());
  }
}

}  // namespace
