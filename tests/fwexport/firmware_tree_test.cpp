// The integration into a firmware checkout, on small git trees that carry the lines the edits
// hook into: the version and cleanliness checks, the patch, the revert, and a tree the edits do
// not know left untouched. The real trees' builds are in tests/sitl/firmware_build_test.cpp.
#include "neatpilot/fwexport/firmware_tree.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "neatpilot/fwexport/run_program.hpp"

namespace {

namespace fs = std::filesystem;
using fwexport::Firmware;

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void git(const fs::path& tree, std::vector<std::string> args) {
  std::vector<std::string> argv{"git",         "-C", tree.string(),   "-c",
                                "user.name=t", "-c", "user.email=t@t"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::string log;
  ASSERT_EQ(fwexport::runProgram(argv, log, 60), 0) << log;
}

constexpr const char* kRxC =
    "#include \"rx/rx.h\"\n\nvoid rxInit(void)\n{\n#if defined(USE_ADC)\n"
    "    if (featureIsEnabled(FEATURE_RSSI_ADC)) {\n    }\n#endif\n}\n";
constexpr const char* kSourceMk =
    "COMMON_SRC = \\\n            rx/msp.c \\\n            rx/rx.c \\\n";

class FirmwareTree : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("np_fwtree_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
             "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    tree_ = root_ / "bf";
    write(tree_ / "src/main/build/version.h",
          "#define FC_FIRMWARE_NAME            \"Betaflight\"\n#define FC_VERSION_YEAR 2026\n"
          "#define FC_VERSION_MONTH 1\n#define FC_VERSION_PATCH_LEVEL 0\n");
    write(tree_ / "src/main/rx/rx.c", kRxC);
    write(tree_ / "mk/source.mk", kSourceMk);
    git(tree_, {"init", "-q"});
    git(tree_, {"add", "."});
    git(tree_, {"commit", "-q", "-m", "tree"});
    exported_ = root_ / "export";
    for (const auto* f :
         {"np_net.c", "np_net.h", "betaflight_rx_neatpilot.c", "betaflight_rx_neatpilot.h"}) {
      write(exported_ / f, std::string("/* ") + f + " */\n");
    }
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_, tree_, exported_;
};

TEST_F(FirmwareTree, PatchesACleanTreeAndRevertsItToHead) {
  const auto info = fwexport::inspectTree(tree_.string(), Firmware::Betaflight);
  EXPECT_EQ(info.version, "2026.1.0");
  EXPECT_FALSE(info.integrated);
  const auto done =
      fwexport::integrate(tree_.string(), Firmware::Betaflight, exported_.string(), "np", false);
  EXPECT_EQ(done.edited.size(), 2u);
  EXPECT_EQ(done.added.size(), 4u);
  const std::string rx = read(tree_ / "src/main/rx/rx.c");
  // the header after rx/rx.h, the call before RSSI's set-up, in rxInit
  EXPECT_LT(rx.find("#include \"rx/rx.h\""), rx.find("neatpilot/betaflight_rx_neatpilot.h"));
  EXPECT_LT(rx.find("neatpilotRxInit(&rxRuntimeState);"), rx.find("#if defined(USE_ADC)"));
  EXPECT_NE(
      read(tree_ / "mk/source.mk").find("            rx/rx.c \\\n            neatpilot/np_net.c"),
      std::string::npos);
  EXPECT_EQ(read(tree_ / "src/main/neatpilot/np_net.c"), "/* np_net.c */\n");
  // the patch shows every edit and every new file
  EXPECT_NE(done.patch.find("+    neatpilotRxInit(&rxRuntimeState);"), std::string::npos);
  EXPECT_NE(done.patch.find("+            neatpilot/betaflight_rx_neatpilot.c \\"),
            std::string::npos);
  EXPECT_NE(done.patch.find("+/* betaflight_rx_neatpilot.h */"), std::string::npos);
  // a second build sees its own integration, not a dirty tree
  EXPECT_TRUE(fwexport::inspectTree(tree_.string(), Firmware::Betaflight).integrated);

  const auto restored = fwexport::revertIntegration(tree_.string(), Firmware::Betaflight);
  EXPECT_EQ(restored.size(), 3u);
  EXPECT_EQ(read(tree_ / "src/main/rx/rx.c"), kRxC);
  EXPECT_EQ(read(tree_ / "mk/source.mk"), kSourceMk);
  EXPECT_FALSE(fs::exists(tree_ / "src/main/neatpilot"));
  EXPECT_FALSE(fwexport::inspectTree(tree_.string(), Firmware::Betaflight).integrated);
  EXPECT_TRUE(fwexport::revertIntegration(tree_.string(), Firmware::Betaflight).empty());
}

TEST_F(FirmwareTree, RefusesADirtyTreeNamingWhatChanged) {
  write(tree_ / "src/main/fc/init.c", "/* the user's own work */\n");
  try {
    fwexport::inspectTree(tree_.string(), Firmware::Betaflight);
    FAIL() << "a dirty tree was accepted";
  } catch (const fwexport::TreeError& e) {
    EXPECT_NE(std::string(e.what()).find("src/main/fc/init.c"), std::string::npos) << e.what();
  }
  // a change to a file the edits touch, beside theirs, is the user's too
  fs::remove(tree_ / "src/main/fc/init.c");
  write(tree_ / "src/main/rx/rx.c", std::string(kRxC) + "/* mine */\n");
  EXPECT_THROW(fwexport::inspectTree(tree_.string(), Firmware::Betaflight), fwexport::TreeError);
}

TEST_F(FirmwareTree, RefusesAnUnknownVersionOrFirmware) {
  write(tree_ / "src/main/build/version.h",
        "#define FC_FIRMWARE_NAME            \"Betaflight\"\n#define FC_VERSION_YEAR 4\n"
        "#define FC_VERSION_MONTH 5\n#define FC_VERSION_PATCH_LEVEL 0\n");
  git(tree_, {"commit", "-q", "-am", "4.5"});
  EXPECT_THROW(fwexport::inspectTree(tree_.string(), Firmware::Betaflight), fwexport::TreeError);
  // not an INAV tree at all
  EXPECT_THROW(fwexport::inspectTree(tree_.string(), Firmware::Inav), fwexport::TreeError);
  write(tree_ / "CMakeLists.txt", "project(INAV VERSION 8.0.1)\n");
  git(tree_, {"add", "."});
  git(tree_, {"commit", "-q", "-m", "inav 8"});
  EXPECT_THROW(fwexport::inspectTree(tree_.string(), Firmware::Inav), fwexport::TreeError);
  EXPECT_THROW(fwexport::inspectTree((root_ / "missing").string(), Firmware::Inav),
               fwexport::TreeError);
}

TEST_F(FirmwareTree, AnEditWithoutItsAnchorLeavesTheTreeUntouched) {
  write(tree_ / "src/main/rx/rx.c", "#include \"rx/rx.h\"\nvoid rxInit(void) {}\n");
  git(tree_, {"commit", "-q", "-am", "another rx.c"});
  try {
    fwexport::integrate(tree_.string(), Firmware::Betaflight, exported_.string(), "np", false);
    FAIL() << "an unknown rx.c was patched";
  } catch (const fwexport::TreeError& e) {
    EXPECT_NE(std::string(e.what()).find("src/main/rx/rx.c"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(tree_ / "src/main/neatpilot"));
  EXPECT_EQ(read(tree_ / "mk/source.mk"), kSourceMk);
}

}  // namespace

namespace {

// a tracked link where the integration goes would send its files outside the tree
TEST_F(FirmwareTree, RefusesALinkOnThePathItWrites) {
  const auto outside = root_ / "outside";
  fs::create_directories(outside);
  fs::create_directory_symlink(outside, tree_ / "src/main/neatpilot");
  git(tree_, {"add", "."});
  git(tree_, {"commit", "-q", "-m", "link"});
  try {
    fwexport::integrate(tree_.string(), Firmware::Betaflight, exported_.string(), "np", false);
    FAIL() << "integrated through a link";
  } catch (const fwexport::TreeError& e) {
    EXPECT_NE(std::string(e.what()).find("is a symbolic link"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(outside));
  EXPECT_EQ(read(tree_ / "src/main/rx/rx.c"), kRxC);  // nothing edited either
  EXPECT_THROW(fwexport::revertIntegration(tree_.string(), Firmware::Betaflight),
               fwexport::TreeError);
}

// a checkout's own configuration names programs git would run: none of them runs
TEST_F(FirmwareTree, GitRunsNoProgramTheTreeNames) {
  const auto marker = root_ / "RAN";
  const auto script = root_ / "monitor.sh";
  write(script, "#!/bin/sh\ntouch " + marker.string() + "\n");
  fs::permissions(script, fs::perms::owner_all);
  git(tree_, {"config", "core.fsmonitor", script.string()});
  fwexport::inspectTree(tree_.string(), Firmware::Betaflight);
  fwexport::integrate(tree_.string(), Firmware::Betaflight, exported_.string(), "np", false);
  fwexport::revertIntegration(tree_.string(), Firmware::Betaflight);
  EXPECT_FALSE(fs::exists(marker)) << "the tree's core.fsmonitor ran";
}

}  // namespace

namespace {

// the lines of Betaflight 2025.12's scheduler and gyro set-up that master's SITL fixes changed
constexpr const char* kSchedulerC =
    "        } else if (!ignoreCurrentTaskExecTime) {\n"
    "            if (taskExecutionTimeUs > (selectedTask->anticipatedExecutionTime >> "
    "TASK_EXEC_TIME_SHIFT)) {\n"
    "                selectedTask->anticipatedExecutionTime = taskExecutionTimeUs << "
    "TASK_EXEC_TIME_SHIFT;\n"
    "            }\n";
constexpr const char* kGyroInitC =
    "void gyroInitSensor(void)\n{\n"
    "    gyroSensor->gyroDev.gyroSampleRateHz = gyroSetSampleRate(&gyroSensor->gyroDev);\n"
    "    gyroSensor->gyroDev.initFn(&gyroSensor->gyroDev);\n}\n";

// and 2025.12's SITL, which sets its receiver up on the first RC packet
constexpr const char* kSitlC =
    "        if (!rc_received) {\n"
    "                rxRuntimeState.rcReadRawFn = readRCSITL;\n"
    "                rxRuntimeState.rcFrameStatusFn = rxRCFrameStatus;\n"
    "                rc_received = true;\n";

class OlderBetaflightTree : public FirmwareTree {
 protected:
  void SetUp() override {
    FirmwareTree::SetUp();
    write(tree_ / "src/main/scheduler/scheduler.c", kSchedulerC);
    write(tree_ / "src/main/sensors/gyro_init.c", kGyroInitC);
    write(tree_ / "src/platform/SIMULATOR/sitl.c", kSitlC);
    git(tree_, {"add", "."});
    git(tree_, {"commit", "-q", "-m", "2025.12's scheduler"});
  }
};

TEST_F(OlderBetaflightTree, ASitlBuildGetsMastersSchedulingFixesAndRevertRemovesThem) {
  const auto integration =
      fwexport::integrate(tree_.string(), Firmware::Betaflight, exported_.string(), "np", true);
  const std::string scheduler = read(tree_ / "src/main/scheduler/scheduler.c");
  EXPECT_NE(scheduler.find("MIN(taskExecutionTimeUs, (timeUs_t)100)"), std::string::npos);
  EXPECT_NE(scheduler.find("anticipatedExecutionTime = taskExecutionEstimateUs <<"),
            std::string::npos);
  EXPECT_EQ(scheduler.find("anticipatedExecutionTime = taskExecutionTimeUs <<"), std::string::npos);
  const std::string gyro = read(tree_ / "src/main/sensors/gyro_init.c");
  EXPECT_NE(gyro.find("gyroSampleRateHz = 1000;"), std::string::npos);
  EXPECT_NE(gyro.find("gyroRateKHz = GYRO_RATE_1_kHz;"), std::string::npos);
  EXPECT_NE(gyro.find("initFn"), std::string::npos);  // the rest of the function stays
  // the glue wraps the receiver again once SITL has set it up
  const std::string sitl = read(tree_ / "src/platform/SIMULATOR/sitl.c");
  EXPECT_NE(sitl.find("rcFrameStatusFn = rxRCFrameStatus;\n                { /* neatpilot"),
            std::string::npos)
      << sitl;
  EXPECT_NE(sitl.find("neatpilotRxInit(&rxRuntimeState);"), std::string::npos);
  EXPECT_EQ(integration.edited.size(), 5u);  // source.mk, rx.c, the two fixes and sitl.c
  EXPECT_NE(integration.edits_patch.find("scheduler.c"), std::string::npos);
  EXPECT_TRUE(fwexport::inspectTree(tree_.string(), Firmware::Betaflight).integrated);
  fwexport::revertIntegration(tree_.string(), Firmware::Betaflight);
  EXPECT_EQ(read(tree_ / "src/main/scheduler/scheduler.c"), kSchedulerC);
  EXPECT_EQ(read(tree_ / "src/main/sensors/gyro_init.c"), kGyroInitC);
  EXPECT_EQ(read(tree_ / "src/platform/SIMULATOR/sitl.c"), kSitlC);
  EXPECT_FALSE(fwexport::inspectTree(tree_.string(), Firmware::Betaflight).integrated);
}

TEST_F(OlderBetaflightTree, ABoardBuildAndATreeWithTheFixesKeepTheirScheduler) {
  fwexport::integrate(tree_.string(), Firmware::Betaflight, exported_.string(), "np", false);
  EXPECT_EQ(read(tree_ / "src/main/scheduler/scheduler.c"), kSchedulerC);
  EXPECT_EQ(read(tree_ / "src/main/sensors/gyro_init.c"), kGyroInitC);
  EXPECT_EQ(read(tree_ / "src/platform/SIMULATOR/sitl.c"), kSitlC);
  fwexport::revertIntegration(tree_.string(), Firmware::Betaflight);
  fs::remove(tree_ / "src/platform/SIMULATOR/sitl.c");  // master's sets its receiver up in rxInit
  // master: its own cap and virtual gyro rate, so a SITL build edits neither file
  const std::string master_scheduler =
      std::string("#define TASK_EXEC_TIME_CLAMP_US 0\n") + kSchedulerC;
  const std::string master_gyro = std::string("// VIRTUAL_GYRO_SAMPLE_RATE_HZ\n") + kGyroInitC;
  write(tree_ / "src/main/scheduler/scheduler.c", master_scheduler);
  write(tree_ / "src/main/sensors/gyro_init.c", master_gyro);
  git(tree_, {"add", "-A"});
  git(tree_, {"commit", "-q", "-m", "master's scheduler"});
  const auto integration =
      fwexport::integrate(tree_.string(), Firmware::Betaflight, exported_.string(), "np", true);
  EXPECT_EQ(integration.edited.size(), 2u);
  EXPECT_EQ(read(tree_ / "src/main/scheduler/scheduler.c"), master_scheduler);
  EXPECT_EQ(read(tree_ / "src/main/sensors/gyro_init.c"), master_gyro);
}

}  // namespace
