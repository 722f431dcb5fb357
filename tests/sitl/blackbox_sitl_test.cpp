// A Betaflight SITL flight's blackbox log, decoded by Betaflight's own blackbox_decode: every
// row's values as neatpilot's CSV has them. Runs when NEATPILOT_BETAFLIGHT_SITL names the SITL
// binary and NEATPILOT_BLACKBOX_DECODE the decoder (betaflight/blackbox-tools).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "blackbox_reader.hpp"
#include "run_process.hpp"
#include "sitl_binary.hpp"

namespace {

namespace fs = std::filesystem;

TEST(BetaflightSitlBlackbox, ItsDecoderReadsEveryRowAsNeatpilotWroteIt) {
  const auto sitl = nptest::takeSitlBinary("NEATPILOT_BETAFLIGHT_SITL");
  const char* decoder = std::getenv("NEATPILOT_BLACKBOX_DECODE");
  if (sitl.empty() || !decoder || !*decoder) {
    GTEST_SKIP() << "set NEATPILOT_BETAFLIGHT_SITL and NEATPILOT_BLACKBOX_DECODE";
  }
  const auto dir = fs::temp_directory_path() / ("neatpilot_sitl_bbl_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto log = (dir / "sitl.bbl").string();
  const auto csv = (dir / "sitl.csv").string();
  const auto r = nptest::runProcess(
      {NEATPILOT_EXE, "fly", "--fc", "betaflight-sitl", "--sitl-binary", sitl, "--duration", "10",
       "--seed", "3", "--blackbox", log, "--blackbox-csv", csv, "--log-level", "warn"},
      240);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto decoded = nptest::runProcess({decoder, log}, 120);
  ASSERT_EQ(decoded.exit_code, 0) << decoded.err;
  const auto theirs = nptest::readBlackboxCsv((dir / "sitl.01.csv").string());
  const auto ours = nptest::readBlackboxCsv(csv);
  // 10 s of exchanges at SITL's 500 Hz, each one logged
  EXPECT_NEAR(static_cast<double>(ours.rows.size()), 5000, 5);
  EXPECT_EQ(nptest::firstDifferenceBeyondRounding(theirs, ours), "");
  // the firmware that flew names itself in the header, with the PID gains it reported
  const auto header = nptest::readBlackboxFile(log).header;
  EXPECT_EQ(header.at("Firmware revision").rfind("Betaflight 20", 0), 0u)
      << header.at("Firmware revision");
  EXPECT_NE(header.at("Firmware revision").find("SITL"), std::string::npos);
  EXPECT_FALSE(header.at("rollPID").empty());
  // SITL flew: its motors above idle, the throttle up
  const int motor = ours.column("motor[0]");
  double top = 0;
  for (const auto& row : ours.rows) top = std::max(top, row[motor]);
  EXPECT_GT(top, 500);
}

}  // namespace
