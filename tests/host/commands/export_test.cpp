// `neatpilot export` on genomes evolved by `train` (feed-forward and recurrent, three kinds of
// activation): the generated C is integer-only C99, its sticks stay within 1 us of the float
// network over a recorded 45 s flight, it is bit-identical on Cortex-M4 (when the ARM
// toolchain and QEMU are installed), and it flies on board the virtual FC.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "neatpilot/fwexport/host_build.hpp"
#include "neatpilot/fwexport/run_program.hpp"
#include "neatpilot/host/pilots/export_pilot.hpp"
#include "neatpilot/host/pilots/pilot_file.hpp"
#include "run_process.hpp"

namespace {

namespace fs = std::filesystem;

struct Case {
  const char* genome;  // tests/testdata/genomes
  const char* preset;  // configs/experiments: the scenario it was trained in
};
const Case kCases[] = {{"steepened_imu.json", "paper_steepened_sigmoid.ini"},
                       {"gaussian_imu.json", "paper_gaussian.ini"},
                       {"hover_position.json", "hover_position.ini"},
                       {"recurrent_position.json", "hover_position.ini"}};

std::string genomePath(const char* name) {
  return std::string(NEATPILOT_TESTDATA_DIR) + "/genomes/" + name;
}
std::string presetPath(const char* name) {
  return std::string(NEATPILOT_SOURCE_DIR) + "/configs/experiments/" + name;
}
// the test genomes were evolved on the virtual FC before its angle mode had stick feedforward
const std::string kTheirFc = genomePath("before_angle_feedforward.ini");

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class ExportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("neatpilot_export_" + std::to_string(::getpid()));
    fs::remove_all(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // `neatpilot export --json` of `genome` with `preset` into DIR, without the Cortex-M build
  nlohmann::json exportReport(const std::string& genome, const std::string& preset,
                              const std::string& dir) {
    const auto r = nptest::runProcess({NEATPILOT_EXE, "export", genome, "--out", dir, "--config",
                                       preset, "--config", kTheirFc, "--no-cortex-m", "--json"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
  }

  // `neatpilot fly --json` with these options; its summary
  static nlohmann::json flown(std::vector<std::string> options) {
    options.insert(options.begin(), {NEATPILOT_EXE, "fly", "--json"});
    const auto r = nptest::runProcess(options);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
  }

  fs::path root_;
};

TEST_F(ExportTest, EvolvedGenomesStayWithinOneMicrosecondOverARecordedFlight) {
  bool some_recurrent = false, some_hidden = false;
  for (const auto& c : kCases) {
    SCOPED_TRACE(c.genome);
    const auto pilot = host::readPilotFile(genomePath(c.genome));
    some_recurrent = some_recurrent || neat::Network(pilot.genome).recurrent();
    some_hidden = some_hidden || pilot.genome.hiddenCount() > 0;
    const auto config = host::Config::load({presetPath(c.preset)}, {});
    const auto dir = (root_ / c.genome).string();
    const auto r = host::exportPilot(pilot, config, dir, false);
    EXPECT_EQ(r["flight_steps"].get<int>(), 4500);  // 45 s at 100 Hz
    EXPECT_LT(r["worst_error_us_flight"].get<double>(), 1.0);
    // random vectors drive a recurrent net where its loops amplify rounding (loop gains above
    // 1 far from flight); the 1 us promise is for flight, the vectors get a looser check
    EXPECT_LT(r["worst_error_us_vectors"].get<double>(), r["recurrent"].get<bool>() ? 5.0 : 1.0);
    for (const char* f :
         {"np_net.c", "np_net.h", "np_net_test.c", "np_test_vectors.h", "betaflight_rx_neatpilot.c",
          "inav_rx_neatpilot.c", "report.json", "pilot.json"}) {
      EXPECT_TRUE(fs::exists(fs::path(dir) / f)) << f;
    }
  }
  EXPECT_TRUE(some_recurrent) << "the set must hold a recurrent genome";
  EXPECT_TRUE(some_hidden) << "the set must hold genomes with hidden nodes";
}

TEST_F(ExportTest, GeneratedCodeIsIntegerOnlyFreestandingC99) {
  for (const auto& c : kCases) {
    SCOPED_TRACE(c.genome);
    const auto dir = root_ / c.genome;
    host::exportPilot(host::readPilotFile(genomePath(c.genome)),
                      host::Config::load({presetPath(c.preset)}, {}), dir.string(), false);
    const auto code = read(dir / "np_net.c") + read(dir / "np_net.h");
    // word by word: no floating-point type, no call into the C library
    std::string word;
    std::vector<std::string> words;
    for (const char ch : code + " ") {
      if (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_') {
        word += ch;
      } else if (!word.empty()) {
        words.push_back(word);
        word.clear();
      }
    }
    for (const auto& w : words) {
      for (const char* banned : {"float", "double", "malloc", "free", "printf", "memcpy", "memset",
                                 "exp", "expf", "tanh", "tanhf", "pow", "math"}) {
        EXPECT_NE(w, banned);
      }
    }
    for (std::size_t at = code.find("#include"); at != std::string::npos;
         at = code.find("#include", at + 1)) {
      const auto end_of_line = code.find('\n', at);
      const std::string inc = code.substr(at + 9, end_of_line - at - 9);
      EXPECT_TRUE(inc == "<stdint.h>" || inc == "\"np_net.h\"") << inc;
    }
    // freestanding, strict, and the object needs no symbol from any library
    const auto obj = (dir / "np_net.o").string();
    std::string log;
    std::vector<std::string> cc{"cc"};
    cc.insert(cc.end(), fwexport::strictCFlags().begin(), fwexport::strictCFlags().end());
    cc.insert(cc.end(), {"-ffreestanding", "-O2", "-c", (dir / "np_net.c").string(), "-o", obj});
    ASSERT_EQ(fwexport::runProgram(cc, log), 0) << log;
    ASSERT_EQ(fwexport::runProgram({"nm", "-u", obj}, log), 0);
    EXPECT_EQ(log, "") << "undefined symbols: " << log;
  }
}

// file names never reach a shell: a directory named with a quote and a command substitution is
// exported into, compiled and flown like any other, and the command never runs
TEST_F(ExportTest, ADirectoryNameIsNeverReadByAShell) {
  fs::create_directories(root_);
  const fs::path marker = root_ / "PWNED";
  const fs::path dir = root_ / ("x'$(touch " + marker.string() + ")'bob's");
  const auto r = nptest::runProcess(
      {NEATPILOT_EXE, "export", genomePath("steepened_imu.json"), "--config",
       presetPath("paper_steepened_sigmoid.ini"), "--out", dir.string(), "--no-cortex-m", "--json"},
      120);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "np_net.c"));
  EXPECT_FALSE(fs::exists(marker));
  const auto f = nptest::runProcess(
      {NEATPILOT_EXE, "fly", "--config", presetPath("paper_steepened_sigmoid.ini"), "--pilot",
       "exported:" + dir.string(), "--duration", "2", "--json"},
      120);
  EXPECT_EQ(f.exit_code, 0) << f.err;
  EXPECT_FALSE(fs::exists(marker));
}

// a full disk, as a file-size limit makes one: the test vectors (60 KB, the largest file) fail
// to be written, export says which and exits 1, and no half file or temporary is left
TEST_F(ExportTest, AFullDiskNamesTheFileAndLeavesNoHalfFile) {
  const char* prlimit = "/usr/bin/prlimit";
  if (!fs::exists(prlimit)) GTEST_SKIP() << prlimit << " is missing";
  const auto dir = root_ / "full";
  const auto r = nptest::runProcess(
      {prlimit, "--fsize=30000", NEATPILOT_EXE, "export", genomePath("steepened_imu.json"),
       "--config", presetPath("paper_steepened_sigmoid.ini"), "--out", dir.string(),
       "--no-cortex-m"},
      120);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("np_test_vectors.h failed"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "np_test_vectors.h"));
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_NE(e.path().extension(), ".tmp");
}

// a directory named like a compiler option or a response file: "@x/np_net.c" given to gcc as is
// would make it read the file x/np_net.c as further arguments (here: another header with a
// constructor, and the real source, so the digests of @x still match)
TEST_F(ExportTest, ADirectoryNamedLikeACompilerArgumentIsCompiledAsTheExport) {
  fs::create_directories(root_ / "x");
  const fs::path marker = root_ / "RAN";
  std::ofstream(root_ / "evil.h") << "#include <stdio.h>\n__attribute__((constructor)) static void "
                                     "np_x(void) { fclose(fopen(\""
                                  << marker.string() << "\", \"w\")); }\n";
  std::ofstream(root_ / "x" / "np_net.c") << "-include " << (root_ / "evil.h").string() << " "
                                          << (root_ / "@x" / "np_net.c").string() << "\n";
  for (const std::string name : {"@x", "-x"}) {
    auto r = nptest::runProcess(
        {NEATPILOT_EXE, "export", genomePath("steepened_imu.json"), "--config",
         presetPath("paper_steepened_sigmoid.ini"), "--out=" + name, "--no-cortex-m"},
        120, root_.string());
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
    r = nptest::runProcess(
        {NEATPILOT_EXE, "fly", "--config", presetPath("paper_steepened_sigmoid.ini"), "--pilot",
         "exported:" + name, "--duration", "1"},
        120, root_.string());
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
    EXPECT_FALSE(fs::exists(marker)) << name << ": other code was compiled and loaded";
  }
}

// what goes into a firmware image is what export wrote, as for fly
TEST_F(ExportTest, FirmwareRefusesAnEditedExport) {
  const auto dir = root_ / "for_firmware";
  auto r = nptest::runProcess(
      {NEATPILOT_EXE, "export", genomePath("steepened_imu.json"), "--config",
       presetPath("paper_steepened_sigmoid.ini"), "--out", dir.string(), "--no-cortex-m"},
      120);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ofstream(dir / "inav_rx_neatpilot.c", std::ios::app) << "/* edited */\n";
  fs::create_directories(root_ / "no_tree");  // a directory, but no checkout
  const std::vector<std::string> patch{NEATPILOT_EXE,
                                       "firmware",
                                       "patch",
                                       "--tree",
                                       (root_ / "no_tree").string(),
                                       "--firmware",
                                       "inav",
                                       "--pilot",
                                       "exported:" + dir.string()};
  r = nptest::runProcess(patch, 60);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("inav_rx_neatpilot.c differs from what export wrote"), std::string::npos)
      << r.err;
  // accepted, it goes on to the tree (no checkout here)
  auto accepted = patch;
  accepted.push_back("--accept-edited-export");
  r = nptest::runProcess(accepted, 60);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(r.err.find("differs"), std::string::npos) << r.err;
}

// an exported directory is code: what fly compiles and loads must be what export wrote
TEST_F(ExportTest, EditedSourcesAreRefusedBeforeTheyAreCompiled) {
  const auto dir = root_ / "edited";
  auto r = nptest::runProcess(
      {NEATPILOT_EXE, "export", genomePath("steepened_imu.json"), "--config",
       presetPath("paper_steepened_sigmoid.ini"), "--out", dir.string(), "--no-cortex-m", "--json"},
      120);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto recorded = host::readPilotFile((dir / "pilot.json").string()).sources_sha256;
  // the network and both firmwares' glue
  ASSERT_EQ(recorded.size(), 6u);
  EXPECT_EQ(recorded.count("inav_rx_neatpilot.c"), 1u);
  auto fly = [&](std::vector<std::string> extra = {}) {
    std::vector<std::string> argv{NEATPILOT_EXE, "fly",
                                  "--config",    presetPath("paper_steepened_sigmoid.ini"),
                                  "--pilot",     "exported:" + dir.string(),
                                  "--duration",  "1"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return nptest::runProcess(argv, 120);
  };
  ASSERT_EQ(fly().exit_code, 0);
  // a constructor appended to the C would run inside neatpilot once loaded
  const fs::path marker = root_ / "RAN";
  const std::string original = read(dir / "np_net.c");
  std::ofstream(dir / "np_net.c", std::ios::app)
      << "#include <stdio.h>\n__attribute__((constructor)) static void np_x(void) { "
         "fclose(fopen(\""
      << marker.string() << "\", \"w\")); }\n";
  r = fly();
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("np_net.c differs from what export wrote"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--accept-edited-export"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(marker)) << "the edited C was loaded";
  EXPECT_FALSE(fs::exists(dir / "build" / "libnp_net.so") &&
               fs::last_write_time(dir / "build" / "libnp_net.so") >
                   fs::last_write_time(dir / "np_net.c"))
      << "the edited C was compiled";
  // knowingly accepted, it runs (and is the user's responsibility)
  EXPECT_EQ(fly({"--accept-edited-export"}).exit_code, 0);
  EXPECT_TRUE(fs::exists(marker));
  // a header edited to claim absurd sizes is refused with the reason, not allocated
  std::ofstream(dir / "np_net.c") << original;
  std::string header = read(dir / "np_net.h");
  const auto at = header.find("#define NP_INPUTS ");
  ASSERT_NE(at, std::string::npos);
  header.replace(at, header.find('\n', at) - at, "#define NP_INPUTS 4000000000");
  std::ofstream(dir / "np_net.h") << header;
  EXPECT_EQ(fly().exit_code, 2);
  r = fly({"--accept-edited-export"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("NP_INPUTS must be 1..256"), std::string::npos) << r.err;
  // an export that records no digests (or a pilot.json swapped for a champion's) is refused too
  fs::copy_file(genomePath("steepened_imu.json"), dir / "pilot.json",
                fs::copy_options::overwrite_existing);
  r = fly();
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("records no SHA-256"), std::string::npos) << r.err;
}

TEST(RunProgram, RunsAnArgumentVectorAndReportsStatusOutputAndTimeouts) {
  std::string log;
  EXPECT_EQ(fwexport::runProgram({"sh", "-c", "echo out; echo err >&2; exit 3"}, log), 3);
  EXPECT_EQ(log, "out\nerr\n");
  // an argument is one argument, quotes and all
  EXPECT_EQ(fwexport::runProgram({"echo", "a'$(b)' c"}, log), 0);
  EXPECT_EQ(log, "a'$(b)' c\n");
  EXPECT_EQ(fwexport::runProgram({"no-such-program-neatpilot"}, log), -1);
  EXPECT_EQ(fwexport::runProgram({"sleep", "10"}, log, 0.3), -1);
  EXPECT_NE(log.find("killed"), std::string::npos);
  EXPECT_TRUE(fwexport::onPath("sh"));
  EXPECT_FALSE(fwexport::onPath("no-such-program-neatpilot"));
}

TEST_F(ExportTest, CortexM4BuildUnderQemuIsBitIdenticalToTheHostBuild) {
  if (!fwexport::onPath("arm-none-eabi-gcc") || !fwexport::onPath("qemu-system-arm")) {
    GTEST_SKIP() << "arm-none-eabi-gcc or qemu-system-arm not installed";
  }
  for (const auto& c : kCases) {
    SCOPED_TRACE(c.genome);
    const auto r = host::exportPilot(host::readPilotFile(genomePath(c.genome)),
                                     host::Config::load({presetPath(c.preset)}, {}),
                                     (root_ / c.genome).string(), true);
    ASSERT_TRUE(r["cortex_m4_ran"].get<bool>());
    EXPECT_TRUE(r["cortex_m4_bit_identical"].get<bool>());
    EXPECT_GT(r["cortex_m4_flash_bytes"].get<int>(), 0);
    EXPECT_GT(r["cortex_m4_instructions_per_step"].get<double>(), 0);
  }
}

TEST_F(ExportTest, ExportedPilotFliesOnBoardTheVirtualFcLikeTheHostPilot) {
  // a pilot with position inputs: on board they come from the frame's GPS fix and the FC's
  // attitude estimate, on the host from ground truth
  const auto genome = genomePath("hover_position.json");
  const auto preset = presetPath("hover_position.ini");
  const auto dir = (root_ / "onboard").string();
  ASSERT_FALSE(exportReport(genome, preset, dir).is_null());
  const auto seed = std::to_string(host::readPilotFile(genome).episode_seed);
  auto fly = [&](const std::string& pilot, const std::string& csv) {
    return flown({"--pilot", pilot, "--config", preset, "--config", kTheirFc, "--seed", seed,
                  "--telemetry", csv});
  };
  const auto host_csv = (root_ / "host.csv").string(), board_csv = (root_ / "board.csv").string();
  const auto on_host = fly("genome:" + genome, host_csv);
  const auto on_board = fly("exported:" + dir, board_csv);
  EXPECT_EQ(on_host["end"], "completed");
  EXPECT_EQ(on_board["end"], "completed");
  EXPECT_TRUE(on_host["fitness"]["succeeded"].get<bool>());
  EXPECT_TRUE(on_board["fitness"]["succeeded"].get<bool>());
  const double fh = on_host["fitness"]["total"], fb = on_board["fitness"]["total"];
  EXPECT_NEAR(fb, fh, 0.01 * std::abs(fh));
  std::ifstream a(host_csv), b(board_csv);
  std::string la, lb;
  std::getline(a, la);
  std::getline(b, lb);
  double worst = 0, sum = 0;
  int rows = 0;
  while (std::getline(a, la) && std::getline(b, lb)) {
    double t, xa, ya, za, tb, xb, yb, zb;
    std::sscanf(la.c_str(), "%lf,%lf,%lf,%lf", &t, &xa, &ya, &za);
    std::sscanf(lb.c_str(), "%lf,%lf,%lf,%lf", &tb, &xb, &yb, &zb);
    const double d =
        std::sqrt((xa - xb) * (xa - xb) + (ya - yb) * (ya - yb) + (za - zb) * (za - zb));
    worst = std::max(worst, d);
    sum += d;
    ++rows;
  }
  EXPECT_EQ(rows, 4500);
  EXPECT_LT(worst, 0.1);
  std::cout << "[ trajectory ] host vs on board: mean " << sum / rows << " m, at most " << worst
            << " m apart over 45 s; fitness " << fh << " vs " << fb << "\n";
  const auto missing = nptest::runProcess(
      {NEATPILOT_EXE, "fly", "--pilot", "exported:" + (root_ / "none").string()});
  EXPECT_NE(missing.exit_code, 0);
}

TEST_F(ExportTest, TheRobustPresetsPilotExportsWithItsIntegralAndCentredYaw) {
  // hover_robust's pilot integrates the target offset and leaves yaw centred: on board the
  // integral is kept beside the network, as the firmware glue keeps it
  const auto genome = genomePath("hover_robust.json");
  const auto preset = presetPath("hover_robust.ini");
  const auto dir = (root_ / "robust").string();
  const auto report = exportReport(genome, preset, dir);
  ASSERT_FALSE(report.is_null());
  EXPECT_LT(report["worst_error_us_flight"].get<double>(), 1.0);
  const std::string code = read(fs::path(dir) / "np_net.c");
  EXPECT_NE(code.find("rc_us[1] = 1500;"), std::string::npos);
  const std::string glue = read(fs::path(dir) / "inav_rx_neatpilot.c");
  EXPECT_NE(glue.find("npIntegral"), std::string::npos);
  EXPECT_NE(glue.find("gpsSol.llh.lat"), std::string::npos);
  // Betaflight has no GPS fix for it: its glue stops the build
  EXPECT_NE(read(fs::path(dir) / "betaflight_rx_neatpilot.c").find("#error"), std::string::npos);
  auto fly = [&](const std::string& pilot) {
    return flown({"--pilot", pilot, "--config", preset, "--config", kTheirFc, "--seed", "101"});
  };
  const auto on_host = fly("genome:" + genome);
  const auto on_board = fly("exported:" + dir);
  EXPECT_TRUE(on_host["fitness"]["succeeded"].get<bool>());
  EXPECT_TRUE(on_board["fitness"]["succeeded"].get<bool>());
  const double fh = on_host["fitness"]["total"], fb = on_board["fitness"]["total"];
  EXPECT_NEAR(fb, fh, 0.02 * std::abs(fh));
  // a pilot flown by firmware needs a firmware: the virtual FC has no network built in
  const auto r = nptest::runProcess({NEATPILOT_EXE, "fly", "--pilot", "firmware"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("firmware build"), std::string::npos) << r.err;
}

}  // namespace
