#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "neatpilot/host/config/config.hpp"

namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("neatpilot_" + name);
  std::ofstream(path) << text;
  return path.string();
}

std::string errorOf(const std::vector<std::string>& files, const std::vector<std::string>& sets) {
  try {
    host::Config::load(files, sets);
  } catch (const host::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsComeFromTheTable) {
  const host::Config c;
  EXPECT_EQ(c.getInt("msp.timeout_ms"), 250);
  EXPECT_EQ(c.getInt("serial.baud"), 115200);
}

TEST(Config, TableIsSortedAndDefaultsAreValid) {
  const auto table = host::settingsTable();
  for (std::size_t i = 1; i < table.size(); ++i) EXPECT_LT(table[i - 1].key, table[i].key);
  host::Config c;
  for (const auto& s : table) EXPECT_NO_THROW(c.set(s.key, s.default_value, "default"));
}

TEST(Config, LaterFilesOverrideEarlierOnesAndSetOverridesAll) {
  const auto a = writeTemp("a.ini", "[msp]\ntimeout_ms = 100\nretries = 1\n");
  const auto b = writeTemp("b.ini", "# comment\n[msp]\n  timeout_ms=120   # inline comment\n");
  const auto c = host::Config::load({a, b}, {"msp.retries=5"});
  EXPECT_EQ(c.getInt("msp.timeout_ms"), 120);
  EXPECT_EQ(c.getInt("msp.retries"), 5);
}

TEST(Config, ErrorsNameFileLineAndKey) {
  const auto f = writeTemp("bad.ini", "[msp]\ntimeout_ms = 100\ntimeout = 3\n");
  const auto e = errorOf({f}, {});
  EXPECT_NE(e.find("bad.ini:3"), std::string::npos) << e;
  EXPECT_NE(e.find("msp.timeout"), std::string::npos) << e;
  EXPECT_NE(e.find("timeout_ms"), std::string::npos) << e;  // the known keys are suggested
}

TEST(Config, RejectsBadValues) {
  EXPECT_NE(errorOf({}, {"msp.timeout_ms=abc"}).find("not an integer"), std::string::npos);
  EXPECT_NE(errorOf({}, {"msp.timeout_ms=0"}).find("out of range"), std::string::npos);
  EXPECT_NE(errorOf({}, {"msp.retries"}).find("section.key=value"), std::string::npos);
  EXPECT_NE(errorOf({}, {"nosuch.key=1"}).find("no section [nosuch]"), std::string::npos);
  EXPECT_NE(errorOf({"/nonexistent/neatpilot.ini"}, {}).find("cannot open"), std::string::npos);
  const auto f = writeTemp("nosection.ini", "timeout_ms = 3\n");
  EXPECT_NE(errorOf({f}, {}).find("outside any [section]"), std::string::npos);
  const auto g = writeTemp("garbage.ini", "[msp]\nthis is not ini\n");
  EXPECT_NE(errorOf({g}, {}).find("garbage.ini:2"), std::string::npos);
}

// words are checked where numbers are, so dump-config and fly refuse what train would
TEST(Config, RejectsWordsOutsideASettingsVocabulary) {
  const auto f = writeTemp("words.ini", "[neat]\nactivation = bogus\n");
  const auto e = errorOf({f}, {});
  EXPECT_NE(e.find("words.ini:2"), std::string::npos) << e;
  EXPECT_NE(e.find("'bogus' is not one of steepened_sigmoid"), std::string::npos) << e;
  EXPECT_NE(errorOf({}, {"fc.mode=level"}).find("not one of angle, acro"), std::string::npos);
  EXPECT_NE(errorOf({}, {"pilot.yaw=left"}).find("not one of network"), std::string::npos);
  EXPECT_NE(errorOf({}, {"train.aggregate=max"}).find("not one of mean"), std::string::npos);
  EXPECT_NE(errorOf({}, {"pilot.extra_inputs=velocity,bogus"}).find("'bogus' is not an input"),
            std::string::npos);
  EXPECT_NE(errorOf({}, {"pilot.extra_inputs=velocity, velocity"}).find("twice"),
            std::string::npos);
  EXPECT_NE(errorOf({}, {"train.fc=serial"}).find("unknown backend"), std::string::npos);
  // every word the code knows is accepted
  for (const auto* ok : {"neat.activation=relu", "fc.mode=acro", "pilot.yaw=centred",
                         "train.aggregate=quantile", "pilot.extra_inputs=target_body, velocity",
                         "pilot.extra_inputs=", "train.fc=tcp:127.0.0.1:5760"}) {
    EXPECT_EQ(errorOf({}, {ok}), "") << ok;
  }
}

TEST(Config, DumpReproducesTheConfiguration) {
  const auto c = host::Config::load({}, {"msp.timeout_ms=77", "serial.baud=57600"});
  const auto dumped = writeTemp("dump.ini", c.toIni());
  const auto back = host::Config::load({dumped}, {});
  EXPECT_EQ(back.toIni(), c.toIni());
  EXPECT_EQ(back.getInt("msp.timeout_ms"), 77);
}

}  // namespace

namespace {

// a mistyped key names the one meant; one far from any key lists its section's keys
TEST(Config, AMistypedKeyNamesTheNearestOne) {
  try {
    (void)host::Config::load({}, {"fc.angle_limt_deg=20"});
    ADD_FAILURE() << "accepted";
  } catch (const host::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'fc.angle_limit_deg'?"), std::string::npos)
        << e.what();
  }
  try {
    (void)host::Config::load({}, {"fc.zzzzzzzzzzzzzz=1"});
    ADD_FAILURE() << "accepted";
  } catch (const host::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).find("did you mean"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("known in [fc]"), std::string::npos) << e.what();
  }
}

}  // namespace
