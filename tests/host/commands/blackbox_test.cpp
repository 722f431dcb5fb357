// `fly --blackbox`: a flight as a Betaflight blackbox log and blackbox_decode's CSV of it. The
// log is read back by the tests' own reader always, and by Betaflight's blackbox_decode when
// NEATPILOT_BLACKBOX_DECODE names it (built from betaflight/blackbox-tools); both must give
// every frame's values as neatpilot's CSV has them, within the log's rounding to integers.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "blackbox_reader.hpp"
#include "run_process.hpp"

namespace {

namespace fs = std::filesystem;

struct Flight {
  fs::path dir;
  std::string log, csv;
  nptest::ProcessResult result;
};

Flight flyWithBlackbox(const std::string& name, std::vector<std::string> extra = {}) {
  Flight f;
  f.dir = fs::temp_directory_path() / ("neatpilot_bbl_" + std::to_string(::getpid()) + name);
  fs::remove_all(f.dir);
  fs::create_directories(f.dir);
  f.log = (f.dir / "flight.bbl").string();
  f.csv = (f.dir / "flight.csv").string();
  std::vector<std::string> argv{NEATPILOT_EXE,    "fly", "--duration",  "10",
                                "--seed",         "3",   "--blackbox",  f.log,
                                "--blackbox-csv", f.csv, "--log-level", "warn"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  f.result = nptest::runProcess(argv, 120);
  return f;
}

// the log's value of `field` in the CSV's units
double inCsvUnits(const std::string& field, std::int64_t v) {
  return field == "vbatLatest" ? static_cast<double>(v) / 100.0 : static_cast<double>(v);
}

std::string csvName(const std::string& field) {
  if (field == "time") return "time (us)";
  if (field == "vbatLatest") return "vbatLatest (V)";
  return field;
}

// the largest difference over every frame and field between the log and the CSV, in the
// field's log units; fails the test where a column is missing
double largestDifference(const nptest::DecodedBlackbox& log, const nptest::BlackboxCsv& csv) {
  EXPECT_EQ(log.frames.size(), csv.rows.size());
  double worst = 0;
  for (std::size_t i = 0; i < log.fields.size(); ++i) {
    const int c = csv.column(csvName(log.fields[i]));
    EXPECT_GE(c, 0) << log.fields[i];
    if (c < 0) continue;
    const double unit = log.fields[i] == "vbatLatest" ? 0.01 : 1.0;
    for (std::size_t f = 0; f < std::min(log.frames.size(), csv.rows.size()); ++f) {
      const double d =
          std::abs(inCsvUnits(log.fields[i], log.frames[f][i]) - csv.rows[f][c]) / unit;
      if (d > worst) worst = d;
      if (d > 0.5 + 1e-6) {
        ADD_FAILURE() << log.fields[i] << " frame " << f << ": log " << log.frames[f][i] << ", csv "
                      << csv.rows[f][c];
        return d;
      }
    }
  }
  return worst;
}

TEST(FlyBlackbox, ALoopbackFlightsLogHoldsEveryLoopAsItsCsvSays) {
  const auto f = flyWithBlackbox("loop");
  ASSERT_EQ(f.result.exit_code, 0) << f.result.err;
  const auto log = nptest::readBlackboxFile(f.log);
  const auto csv = nptest::readBlackboxCsv(f.csv);
  EXPECT_TRUE(log.ended);
  EXPECT_EQ(log.frames.size(), 10000u);  // 10 s of the virtual FC's 1 kHz loop
  EXPECT_LE(largestDifference(log, csv), 0.5 + 1e-6);
  // what the tools show of the FC that flew: the virtual FC's model and tune
  EXPECT_EQ(log.header.at("Firmware revision").rfind("Betaflight 2025.12", 0), 0u);
  EXPECT_EQ(log.header.at("looptime"), "1000");
  EXPECT_EQ(log.header.at("rollPID"), "45,80,30");
  for (const char* field : {"axisP[0]", "axisI[1]", "axisD[0]", "axisF[2]", "setpoint[3]",
                            "gyroUnfilt[2]", "simPosition[2]", "simWind[0]"}) {
    EXPECT_GE(log.column(field), 0) << field;
  }
  // the flight happened: armed motors above idle, the throttle stick up, the quad off the ground
  const auto column_max = [&](const char* field) {
    std::int64_t m = INT64_MIN;
    for (const auto& frame : log.frames) m = std::max(m, frame[log.column(field)]);
    return m;
  };
  EXPECT_GT(column_max("motor[0]"), 500);
  EXPECT_GT(column_max("rcCommand[3]"), 1300);
  EXPECT_GT(column_max("simPosition[2]"), 100);  // above 1 m
  EXPECT_GT(column_max("setpoint[3]"), 200);
  // and in Betaflight's units: 1 g is acc_1G (2048) on z while the quad rests before arming,
  // the battery full at 4.2 V a cell (16.8 V), the sticks centred at 0 and 1000
  const auto& rest = log.frames.front();
  EXPECT_NEAR(static_cast<double>(rest[log.column("accSmooth[2]")]), 2048, 0.05 * 2048);
  EXPECT_NEAR(static_cast<double>(rest[log.column("accSmooth[0]")]), 0, 0.05 * 2048);
  EXPECT_NEAR(static_cast<double>(rest[log.column("vbatLatest")]), 1680, 5);
  EXPECT_EQ(rest[log.column("rcCommand[0]")], 0);
  EXPECT_EQ(rest[log.column("rcCommand[3]")], 1000);
  EXPECT_EQ(rest[log.column("motor[0]")], 48);  // disarmed: DShot's lowest
}

// the log's height and gyro against the telemetry CSV (written apart from the log) at the same
// moments: in cm and deg/s, not in metres or rad/s; a telemetry row at t is the log's frame at
// t (both take the IMU sample and the truth of that moment)
TEST(FlyBlackbox, ItsUnitsAreTheTelemetrysInBetaflightsScale) {
  const auto dir =
      fs::temp_directory_path() / ("neatpilot_bbl_units_" + std::to_string(::getpid()));
  const auto telemetry = (dir / "t.csv").string();
  fs::create_directories(dir);
  const auto f = flyWithBlackbox("units", {"--telemetry", telemetry});
  ASSERT_EQ(f.result.exit_code, 0) << f.result.err;
  const auto log = nptest::readBlackboxFile(f.log);
  std::ifstream in(telemetry);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  std::vector<std::string> names;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) names.push_back(line);
  const auto at = [&](const char* name) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  const std::size_t t_col = at("time_s"), z_col = at("z_m"), gx_col = at("imu_gx_radps"),
                    gz_col = at("imu_gz_radps");
  ASSERT_LT(gz_col, names.size());
  const int z = log.column("simPosition[2]"), gx = log.column("gyroUnfilt[0]"),
            gz = log.column("gyroUnfilt[2]");
  int compared = 0;
  double largest_rate = 0;
  while (std::getline(in, line)) {
    std::vector<double> row;
    for (std::stringstream ss(line); std::getline(ss, line, ',');) {
      row.push_back(line.empty() ? 0.0 : std::atof(line.c_str()));
    }
    const auto frame = static_cast<std::size_t>(std::llround(row[t_col] * 1000));
    if (frame >= log.frames.size()) continue;
    const auto& v = log.frames[frame];
    ASSERT_NEAR(static_cast<double>(v[z]), row[z_col] * 100, 0.5 + 1e-3) << row[t_col];
    ASSERT_NEAR(static_cast<double>(v[gx]), row[gx_col] * 180 / M_PI, 0.5 + 1e-3) << row[t_col];
    ASSERT_NEAR(static_cast<double>(v[gz]), row[gz_col] * 180 / M_PI, 0.5 + 1e-3) << row[t_col];
    largest_rate = std::max(largest_rate, std::abs(row[gx_col]) * 180 / M_PI);
    ++compared;
  }
  EXPECT_GT(compared, 900);  // 100 Hz over 10 s
  EXPECT_GT(largest_rate, 1.0) << "the gyro never moved: the comparison proved nothing";
  fs::remove_all(dir);
}

TEST(FlyBlackbox, BetaflightsDecoderReadsEveryRowAsNeatpilotWroteIt) {
  const char* decoder = std::getenv("NEATPILOT_BLACKBOX_DECODE");
  if (!decoder || !*decoder) {
    GTEST_SKIP() << "set NEATPILOT_BLACKBOX_DECODE=/path/to/blackbox_decode (blackbox-tools)";
  }
  const auto f = flyWithBlackbox("decode");
  ASSERT_EQ(f.result.exit_code, 0) << f.result.err;
  const auto decoded = nptest::runProcess({decoder, f.log}, 120);
  ASSERT_EQ(decoded.exit_code, 0) << decoded.err;
  const auto theirs = nptest::readBlackboxCsv((f.dir / "flight.01.csv").string());
  const auto ours = nptest::readBlackboxCsv(f.csv);
  EXPECT_EQ(ours.rows.size(), 10000u);
  EXPECT_EQ(nptest::firstDifferenceBeyondRounding(theirs, ours), "");
}

TEST(FlyBlackbox, ARateDenominatorLogsEveryNthLoop) {
  const auto f = flyWithBlackbox("denom", {"--set", "blackbox.rate_denom=4"});
  ASSERT_EQ(f.result.exit_code, 0) << f.result.err;
  const auto log = nptest::readBlackboxFile(f.log);
  ASSERT_EQ(log.frames.size(), 2500u);
  EXPECT_EQ(log.header.at("P interval"), "1/4");
  for (std::size_t k = 0; k < log.frames.size(); ++k) {
    ASSERT_EQ(log.frames[k][0], static_cast<std::int64_t>(4 * k));  // the loop iteration
  }
  EXPECT_LE(largestDifference(log, nptest::readBlackboxCsv(f.csv)), 0.5 + 1e-6);
}

TEST(FlyBlackbox, MisuseIsRefusedAndLeavesNoFile) {
  const auto csv_alone = nptest::runProcess(
      {NEATPILOT_EXE, "fly", "--duration", "2", "--blackbox-csv", "/tmp/x.csv"}, 60);
  EXPECT_EQ(csv_alone.exit_code, 2);
  EXPECT_NE(csv_alone.err.find("--blackbox"), std::string::npos) << csv_alone.err;
  const auto nowhere = nptest::runProcess(
      {NEATPILOT_EXE, "fly", "--duration", "2", "--blackbox", "/nonexistent/dir/f.bbl"}, 60);
  EXPECT_NE(nowhere.exit_code, 0);
  EXPECT_NE(nowhere.err.find("/nonexistent/dir/f.bbl"), std::string::npos) << nowhere.err;
  EXPECT_FALSE(fs::exists("/nonexistent/dir/f.bbl.tmp"));
}

}  // namespace
