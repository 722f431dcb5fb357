// `neatpilot train` as a user runs it: determinism across thread counts, a run killed with
// SIGKILL and resumed, the champion replayed by `fly`, and the refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "blackbox_reader.hpp"
#include "neatpilot/host/training/run_directory.hpp"
#include "neatpilot/host/training/trainer.hpp"
#include "run_process.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

class TrainTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("neatpilot_train_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    // small and quick, but every episode flies its whole length (no early end), so a
    // generation lasts long enough to be killed in the middle
    config_ = (root_ / "small.ini").string();
    std::ofstream(config_) << "[neat]\npopulation_size = 12\nweight_init_range = 0.05\n"
                              "weight_perturb_power = 0.2\n"
                              "[train]\ngenerations = 6\nend_on_crash = false\n"
                              "[scenario]\nduration_s = 6\nstart_z_m = 1.5\ntarget_z_m = 1.5\n";
  }
  void TearDown() override { fs::remove_all(root_); }

  nptest::ProcessResult train(const std::string& dir, const std::vector<std::string>& extra) {
    std::vector<std::string> argv{NEATPILOT_EXE, "train", "--config", config_,
                                  "--out",       dir,     "--seed",   "7"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return nptest::runProcess(argv, 240);
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  static int lines(const fs::path& p) {
    const auto s = read(p);
    return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
  }

  fs::path root_;
  std::string config_;
};

// early generations end in crashes and take a fraction of the later ones: the time left follows
// the latest generations, not the run's mean so far
TEST(GenerationEta, FollowsTheLatestGenerations) {
  host::GenerationEta eta;
  EXPECT_EQ(eta.secondsLeft(10), 0);
  for (const double s : {0.1, 0.1, 0.1, 0.1, 4.0, 5.0, 6.0}) eta.add(s);
  EXPECT_DOUBLE_EQ(eta.secondsLeft(10), 50.0);
  eta.add(3.0);
  EXPECT_DOUBLE_EQ(eta.secondsLeft(2), (5.0 + 6.0 + 3.0) / 3 * 2);
}

TEST_F(TrainTest, OneAndTwoThreadsGiveByteIdenticalRuns) {
  const auto a = (root_ / "one").string(), b = (root_ / "two").string();
  const auto ra = train(a, {"--threads", "1"});
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  const auto rb = train(b, {"--threads", "2"});
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  const auto csv = read(fs::path(a) / "generations.csv");
  EXPECT_EQ(lines(fs::path(a) / "generations.csv"), 7);  // header + 6 generations
  EXPECT_EQ(csv, read(fs::path(b) / "generations.csv"));
  EXPECT_EQ(read(fs::path(a) / "champion.json"), read(fs::path(b) / "champion.json"));
  EXPECT_EQ(read(fs::path(a) / "config.ini"), read(fs::path(b) / "config.ini"));
  // generations count from 1 everywhere: the console, the CSV rows, the champion's file
  EXPECT_NE(ra.err.find("gen   1/6"), std::string::npos) << ra.err;
  EXPECT_NE(csv.find("\n1,"), std::string::npos);
  EXPECT_NE(csv.find("\n6,"), std::string::npos);
  EXPECT_EQ(csv.find("\n0,"), std::string::npos);
  const auto champion = nlohmann::json::parse(read(fs::path(a) / "champion.json"));
  EXPECT_GE(champion["generation"].get<int>(), 1);
  EXPECT_LE(champion["generation"].get<int>(), 6);
  EXPECT_NE(ra.out.find("(generation " + std::to_string(champion["generation"].get<int>()) + ")"),
            std::string::npos)
      << ra.out;
  // every row lists its species' sizes (adding up to the population), ages and distinct ids, as
  // many as the species column counts
  {
    std::istringstream rows(csv);
    std::string line;
    std::getline(rows, line);
    EXPECT_TRUE(line.ends_with(
        ",species,compatibility_threshold,evaluations,validation_fitness,"
        "validation_succeeded,validation_completed,species_sizes,species_ages,species_ids"))
        << line;
    while (std::getline(rows, line)) {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
      ASSERT_EQ(cells.size(), 21u) << line;
      std::istringstream sizes(cells[18]), ages(cells[19]), ids(cells[20]);
      int total = 0, count = 0, ages_seen = 0;
      std::set<int> distinct_ids;
      for (int id = 0; ids >> id;) distinct_ids.insert(id);
      for (int n = 0; sizes >> n;) {
        total += n;
        ++count;
      }
      for (int n = 0; ages >> n;) {
        ++ages_seen;
        EXPECT_GE(n, 0);
      }
      EXPECT_EQ(total, 12) << line;  // population_size in small.ini
      EXPECT_EQ(count, std::stoi(cells[12])) << line;
      EXPECT_EQ(ages_seen, count) << line;
      EXPECT_EQ(static_cast<int>(distinct_ids.size()), count) << line;
    }
  }
  for (const char* f : {"checkpoint.json", "timing.csv", "champion_telemetry.csv", "champion.bbl",
                        "summary.json"}) {
    EXPECT_TRUE(fs::exists(fs::path(a) / f)) << f;
  }
  // the champion's flight as a blackbox log: every FC loop of the flight the CSV shows
  const auto bbl = nptest::readBlackboxFile((fs::path(a) / "champion.bbl").string());
  EXPECT_TRUE(bbl.ended);
  const double rows = lines(fs::path(a) / "champion_telemetry.csv") - 1;  // at 100 Hz
  EXPECT_NEAR(static_cast<double>(bbl.frames.size()), rows * 10, 10);     // at the FC's 1 kHz
  EXPECT_GE(bbl.column("axisP[0]"), 0);
  // the summary's replay of the champion's own episode scores what training scored
  const auto summary = nlohmann::json::parse(read(fs::path(a) / "summary.json"));
  EXPECT_EQ(summary["replay_fitness"].get<double>(), summary["champion_fitness"].get<double>());
  // a different seed is a different run
  const auto c = (root_ / "other").string();
  auto argv = std::vector<std::string>{NEATPILOT_EXE, "train", "--config",  config_, "--out", c,
                                       "--seed",      "8",     "--threads", "2"};
  ASSERT_EQ(nptest::runProcess(argv, 240).exit_code, 0);
  EXPECT_NE(csv, read(fs::path(c) / "generations.csv"));
}

TEST_F(TrainTest, KilledMidGenerationAndResumedEndsWithTheSameChampion) {
  const auto whole = (root_ / "whole").string(), cut = (root_ / "cut").string();
  ASSERT_EQ(train(whole, {"--threads", "2"}).exit_code, 0);
  {
    nptest::BackgroundProcess p({NEATPILOT_EXE, "train", "--config", config_, "--out", cut,
                                 "--seed", "7", "--threads", "2"},
                                root_.string(), (root_ / "cut.log").string());
    // two generations done, the third under way: kill it without warning
    for (int i = 0; i < 2000 && lines(fs::path(cut) / "generations.csv") < 3; ++i) {
      std::this_thread::sleep_for(5ms);
    }
    std::this_thread::sleep_for(30ms);
    p.signal(SIGKILL);
    EXPECT_EQ(p.waitExit(10), 128 + SIGKILL);
  }
  const int done = lines(fs::path(cut) / "generations.csv") - 1;
  EXPECT_GE(done, 2);
  EXPECT_LT(done, 6) << "the run finished before it was killed";
  const auto r =
      nptest::runProcess({NEATPILOT_EXE, "train", "--resume", cut, "--threads", "1"}, 240);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read(fs::path(whole) / "champion.json"), read(fs::path(cut) / "champion.json"));
  EXPECT_EQ(read(fs::path(whole) / "generations.csv"), read(fs::path(cut) / "generations.csv"));
}

TEST_F(TrainTest, CtrlCStopsWithExit130AndTheRunResumes) {
  const auto whole = (root_ / "whole").string(), cut = (root_ / "cut").string();
  ASSERT_EQ(train(whole, {"--threads", "2"}).exit_code, 0);
  {
    nptest::BackgroundProcess p({NEATPILOT_EXE, "train", "--config", config_, "--out", cut,
                                 "--seed", "7", "--threads", "2"},
                                root_.string(), (root_ / "cut.log").string());
    for (int i = 0; i < 2000 && lines(fs::path(cut) / "generations.csv") < 2; ++i) {
      std::this_thread::sleep_for(5ms);
    }
    p.signal(SIGINT);
    EXPECT_EQ(p.waitExit(10), 130);
  }
  EXPECT_LT(lines(fs::path(cut) / "generations.csv") - 1, 6) << "finished before the signal";
  const auto r = nptest::runProcess({NEATPILOT_EXE, "train", "--resume", cut}, 240);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read(fs::path(whole) / "champion.json"), read(fs::path(cut) / "champion.json"));
}

// a second train on a directory in use is refused with the holder's PID and changes nothing;
// once the first has ended, the directory resumes as usual
TEST_F(TrainTest, ARunDirectoryInUseIsRefusedWithTheHoldersPid) {
  const auto dir = (root_ / "busy").string();
  nptest::BackgroundProcess first({NEATPILOT_EXE, "train", "--config", config_, "--out", dir,
                                   "--seed", "7", "--threads", "1", "--generations", "400"},
                                  root_.string(), (root_ / "busy.log").string());
  for (int i = 0; i < 2000 && lines(fs::path(dir) / "generations.csv") < 2; ++i) {
    std::this_thread::sleep_for(5ms);
  }
  const auto rows = read(fs::path(dir) / "config.ini");
  for (const auto& second :
       {std::vector<std::string>{NEATPILOT_EXE, "train", "--resume", dir},
        std::vector<std::string>{NEATPILOT_EXE, "train", "--config", config_, "--out", dir}}) {
    const auto r = nptest::runProcess(second, 60);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("in use"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("PID"), std::string::npos) << r.err;
  }
  EXPECT_EQ(read(fs::path(dir) / "config.ini"), rows);
  first.signal(SIGINT);
  EXPECT_EQ(first.waitExit(10), 130);
  // released: the lock no longer stands in the way of a resume
  const auto r = nptest::runProcess(
      {NEATPILOT_EXE, "train", "--resume", dir, "--generations", "400", "--threads", "1"}, 1);
  EXPECT_EQ(r.err.find("in use"), std::string::npos) << r.err;
}

// the lines of an INI text but those setting `keys`
std::string withoutKeys(const std::string& ini, const std::vector<std::string>& keys) {
  std::istringstream in(ini);
  std::string out, line;
  while (std::getline(in, line)) {
    const bool drop = std::any_of(keys.begin(), keys.end(), [&](const std::string& k) {
      return line.rfind(k + " =", 0) == 0;
    });
    if (!drop) out += line + "\n";
  }
  return out;
}

// A run made before a setting existed records no value for it: resumed, it neither counts as
// edited nor flies the setting's new default, but the FC it began with (here: angle mode without
// stick feedforward), and ends as a run made with that FC from the start
TEST_F(TrainTest, ARunFromBeforeANewSettingResumesWithTheFcItBeganWith) {
  const std::vector<std::string> before{
      "--set", "fc.level_f=0", "--set", "fc.angle_rate_feedforward=true", "--threads", "2"};
  auto args = before;
  args.insert(args.end(), {"--generations", "3"});
  const auto whole = (root_ / "whole").string(), old = (root_ / "old").string();
  ASSERT_EQ(train(whole, args).exit_code, 0);
  args = before;
  args.insert(args.end(), {"--generations", "2"});
  ASSERT_EQ(train(old, args).exit_code, 0);
  // as an older neatpilot wrote them: without the two keys
  const std::vector<std::string> keys{"level_f", "angle_rate_feedforward"};
  const auto ini = fs::path(old) / "config.ini";
  const auto ini_text = withoutKeys(read(ini), keys);  // read before the file is opened anew
  std::ofstream(ini, std::ios::binary) << ini_text;
  const auto cp = fs::path(old) / "checkpoint.json";
  auto j = nlohmann::json::parse(read(cp));
  j["config"] = withoutKeys(j["config"].get<std::string>(), keys);
  std::ofstream(cp, std::ios::binary) << j.dump();

  const auto r = nptest::runProcess(
      {NEATPILOT_EXE, "train", "--resume", old, "--generations", "3", "--threads", "2"}, 240);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read(fs::path(old) / "generations.csv"), read(fs::path(whole) / "generations.csv"));
}

TEST_F(TrainTest, FlyReplaysTheChampionsEpisodeExactly) {
  const auto dir = (root_ / "run").string();
  ASSERT_EQ(train(dir, {"--threads", "2", "--generations", "3"}).exit_code, 0);
  const auto champion = nlohmann::json::parse(read(fs::path(dir) / "champion.json"));
  const auto seed = champion["episode_seed"].get<std::string>();
  const auto r =
      nptest::runProcess({NEATPILOT_EXE, "fly", "--pilot", "genome:" + dir + "/champion.json",
                          "--config", dir + "/config.ini", "--seed", seed, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["fitness"]["total"].get<double>(), champion["genome"]["fitness"].get<double>());
}

// a champion carries the flight it was trained for: flown without its run's config.ini it flies
// exactly as with it, and a setting given on the command line that changes it is named
TEST_F(TrainTest, ChampionFliesItsProfileWithoutTheRunsConfig) {
  const auto dir = (root_ / "run").string();
  ASSERT_EQ(train(dir, {"--threads", "2", "--generations", "2", "--set", "fc.angle_limit_deg=25"})
                .exit_code,
            0);
  const auto champion_file = dir + "/champion.json";
  const auto champion = nlohmann::json::parse(read(champion_file));
  ASSERT_TRUE(champion.contains("profile"));
  EXPECT_EQ(champion["profile"]["fc.angle_limit_deg"], "25");
  EXPECT_EQ(champion["profile"]["scenario.start_z_m"], "1.5");
  EXPECT_FALSE(champion["profile"].contains("neat.population_size"));
  auto fly = [&](const std::string& telemetry, std::vector<std::string> extra) {
    std::vector<std::string> argv{
        NEATPILOT_EXE, "fly", "--pilot",     "genome:" + champion_file,
        "--seed",      "11",  "--telemetry", (root_ / telemetry).string()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return nptest::runProcess(argv);
  };
  const auto bare = fly("bare.csv", {});
  ASSERT_EQ(bare.exit_code, 0) << bare.err;
  EXPECT_EQ(bare.err.find("profile"), std::string::npos) << bare.err;
  const auto with_config = fly("config.csv", {"--config", dir + "/config.ini"});
  ASSERT_EQ(with_config.exit_code, 0) << with_config.err;
  EXPECT_EQ(with_config.err.find("overrides"), std::string::npos) << with_config.err;
  EXPECT_EQ(read(root_ / "bare.csv"), read(root_ / "config.csv"));
  EXPECT_GT(lines(root_ / "bare.csv"), 100);

  const auto changed = fly("changed.csv", {"--set", "fc.angle_limit_deg=40"});
  ASSERT_EQ(changed.exit_code, 0) << changed.err;
  EXPECT_NE(changed.err.find("fc.angle_limit_deg: 25 -> 40"), std::string::npos) << changed.err;
  EXPECT_NE(read(root_ / "bare.csv"), read(root_ / "changed.csv"));
  const auto strict = fly("strict.csv", {"--set", "fc.angle_limit_deg=40", "--strict-profile"});
  EXPECT_EQ(strict.exit_code, 2);
  EXPECT_NE(strict.err.find("fc.angle_limit_deg"), std::string::npos) << strict.err;

  // a file written before profiles: flown as before, with a word that it carries none
  auto old = champion;
  old.erase("profile");
  const auto old_file = (root_ / "old.json").string();
  std::ofstream(old_file) << old.dump(1);
  const auto legacy = nptest::runProcess(
      {NEATPILOT_EXE, "fly", "--pilot", "genome:" + old_file, "--duration", "1"});
  EXPECT_EQ(legacy.exit_code, 0) << legacy.err;
  EXPECT_NE(legacy.err.find("carries no profile"), std::string::npos) << legacy.err;
}

// common random numbers and held-out validation keep what the plain run guarantees: the thread
// count changes nothing, a killed run resumes to the same end, and validation seeds are recorded
TEST_F(TrainTest, RobustRunsAreDeterministicAndResume) {
  const std::vector<std::string> robust{"--set", "train.trials=2",
                                        "--set", "train.validation_episodes=2",
                                        "--set", "train.validation_top=2",
                                        "--set", "randomize.enabled=true",
                                        "--set", "randomize.mass_fraction=0.05",
                                        "--set", "wind.gust_sigma_mps=0.3"};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), robust.begin(), robust.end());
    return extra;
  };
  const auto one = (root_ / "one").string(), cut = (root_ / "cut").string();
  const auto r1 = train(one, with({"--threads", "1", "--generations", "4"}));
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  {
    std::vector<std::string> argv{NEATPILOT_EXE, "train", "--config",      config_,
                                  "--out",       cut,     "--seed",        "7",
                                  "--threads",   "2",     "--generations", "4"};
    argv.insert(argv.end(), robust.begin(), robust.end());
    nptest::BackgroundProcess p(argv, root_.string(), (root_ / "cut.log").string());
    for (int i = 0; i < 4000 && lines(fs::path(cut) / "generations.csv") < 3; ++i) {
      std::this_thread::sleep_for(5ms);
    }
    p.signal(SIGKILL);
    p.waitExit(10);
  }
  EXPECT_LT(lines(fs::path(cut) / "generations.csv") - 1, 4) << "finished before the kill";
  const auto r2 =
      nptest::runProcess({NEATPILOT_EXE, "train", "--resume", cut, "--threads", "2"}, 240);
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(read(fs::path(one) / "generations.csv"), read(fs::path(cut) / "generations.csv"));
  EXPECT_EQ(read(fs::path(one) / "champion.json"), read(fs::path(cut) / "champion.json"));
  // the champion carries its validation score, and the seeds it was picked on are recorded
  const auto champion = nlohmann::json::parse(read(fs::path(one) / "champion.json"));
  EXPECT_EQ(champion["validation"]["episodes"], 2);
  EXPECT_EQ(lines(fs::path(one) / "validation_seeds.csv"), 3);  // header + 2
  const auto csv = read(fs::path(one) / "generations.csv");
  EXPECT_NE(csv.find("validation_fitness"), std::string::npos);
}

// a full disk, as a file-size limit makes one (prlimit; neatpilot ignores SIGXFSZ, so the write
// fails instead of killing it): the file that failed is named, no temporary is left, and the
// files written before stay whole, so the run resumes
TEST_F(TrainTest, AFullDiskNamesTheFileAndLeavesNoHalfFiles) {
  const auto dir = root_ / "full";
  const char* prlimit = "/usr/bin/prlimit";  // util-linux, on every Debian system
  if (!fs::exists(prlimit)) GTEST_SKIP() << prlimit << " is missing";
  auto limited = [&](const char* bytes) {
    return nptest::runProcess(
        {prlimit, std::string("--fsize=") + bytes, NEATPILOT_EXE, "train", "--config", config_,
         "--out", dir.string(), "--seed", "7", "--generations", "2"},
        240);
  };
  auto temporaries = [&] {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ".tmp";
    return n;
  };
  // the checkpoint (about 57 KB) is the first file past 30 KB
  auto r = limited("30000");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("checkpoint.json failed"), std::string::npos) << r.err;
  EXPECT_EQ(temporaries(), 0);
  EXPECT_FALSE(fs::exists(dir / "checkpoint.json"));
  fs::remove_all(dir);
  // the champion's telemetry (about 150 KB) is the only file past 100 KB
  r = limited("100000");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("champion_telemetry.csv failed"), std::string::npos) << r.err;
  EXPECT_EQ(temporaries(), 0);
  EXPECT_FALSE(fs::exists(dir / "champion_telemetry.csv"));
  EXPECT_TRUE(nlohmann::json::accept(read(dir / "checkpoint.json")));
  r = nptest::runProcess({NEATPILOT_EXE, "train", "--resume", dir.string()}, 240);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "champion_telemetry.csv"));
}

TEST_F(TrainTest, RefusesWhatItCannotUse) {
  const auto dir = (root_ / "run").string();
  ASSERT_EQ(train(dir, {"--generations", "1"}).exit_code, 0);
  auto r = train(dir, {});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("already holds a run"), std::string::npos) << r.err;
  r = nptest::runProcess({NEATPILOT_EXE, "train", "--resume", dir, "--set", "neat.recurrent=true"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("config.ini"), std::string::npos) << r.err;
  r = nptest::runProcess({NEATPILOT_EXE, "train", "--resume", (root_ / "nothing").string()});
  EXPECT_EQ(r.exit_code, 2);
  // a config.ini edited since the run began is refused, the run left as it was
  {
    const auto ini = fs::path(dir) / "config.ini";
    const auto text = read(ini);
    const auto at = text.find("population_size = 12");
    ASSERT_NE(at, std::string::npos);
    std::string edited = text;
    edited.replace(at, 20, "population_size = 13");
    std::ofstream(ini, std::ios::binary) << edited;
    const auto checkpoint = read(fs::path(dir) / "checkpoint.json");
    r = nptest::runProcess({NEATPILOT_EXE, "train", "--resume", dir, "--generations", "2"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("not the configuration this run was made with"), std::string::npos)
        << r.err;
    EXPECT_EQ(read(fs::path(dir) / "checkpoint.json"), checkpoint);
    std::ofstream(ini, std::ios::binary) << text;  // restored, it resumes
    r = nptest::runProcess({NEATPILOT_EXE, "train", "--resume", dir, "--generations", "2"}, 120);
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  r = train((root_ / "bad").string(), {"--set", "neat.activation=softmax"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("neat.activation"), std::string::npos) << r.err;
  // a damaged checkpoint is named, and nothing is overwritten
  std::ofstream(fs::path(dir) / "checkpoint.json", std::ios::trunc) << "{\"format\": 3";
  r = nptest::runProcess({NEATPILOT_EXE, "train", "--resume", dir});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("checkpoint.json"), std::string::npos) << r.err;
  EXPECT_EQ(read(fs::path(dir) / "checkpoint.json"), "{\"format\": 3");
  r = nptest::runProcess({NEATPILOT_EXE, "fly", "--pilot", "genome:" + dir + "/nothing.json"});
  EXPECT_NE(r.exit_code, 0);
}

}  // namespace

namespace {

// a row and its header come from one column table: the same number of columns, validation
// columns empty without validation
TEST(RunDirectory, RowsHaveTheirHeadersColumns) {
  auto commas = [](const std::string& s) { return std::count(s.begin(), s.end(), ','); };
  host::GenerationRow row;
  row.species_sizes = "30 10";
  row.species_ages = "4 1";
  row.species_ids = "2 5";
  const auto plain = host::RunDirectory::format(row);
  EXPECT_EQ(commas(plain), commas(host::RunDirectory::generationsHeader()));
  EXPECT_NE(plain.find(",,,30 10,4 1,2 5"), std::string::npos) << plain;
  row.validated = true;
  row.validation_succeeded = 7;
  EXPECT_NE(host::RunDirectory::format(row).find(",7,0,30 10"), std::string::npos);
  EXPECT_EQ(commas(host::RunDirectory::format(host::TimingRow{3, 1.5, 2})),
            commas(host::RunDirectory::timingHeader()));
}

}  // namespace
