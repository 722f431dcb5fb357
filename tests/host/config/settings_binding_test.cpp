// The settings table is the one source of settings: every key in it fills a struct field or is
// read by some part of neatpilot, every key the sources read is in it, and a declared field's
// default is its struct's, written so that it reads back as the same number.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "neatpilot/host/config/config.hpp"
#include "neatpilot/host/config/settings_binding.hpp"
#include "neatpilot/host/config/sim_config.hpp"
#include "neatpilot/sim/airframe/airframe.hpp"

namespace {

namespace fs = std::filesystem;

// the keys passed as literals to Config's getters anywhere in host/ (a plain scan: gcc 12 warns
// inside std::regex in the sanitizer build)
std::set<std::string> keysReadBySources() {
  std::set<std::string> keys;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(NEATPILOT_SOURCE_DIR) / "host")) {
    if (e.path().extension() != ".cpp" && e.path().extension() != ".hpp") continue;
    std::ifstream in(e.path());
    std::stringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    for (const char* getter : {"getDouble(\"", "getInt(\"", "getBool(\"", "getString(\""}) {
      const std::string g = getter;
      for (auto at = s.find(g); at != std::string::npos; at = s.find(g, at + 1)) {
        const auto begin = at + g.size();
        const auto end = s.find("\")", begin);
        if (end == std::string::npos) continue;
        const std::string key = s.substr(begin, end - begin);
        if (key.find('.') != std::string::npos && key.find('"') == std::string::npos) {
          keys.insert(key);
        }
      }
    }
  }
  return keys;
}

std::set<std::string> tableKeys() {
  std::set<std::string> keys;
  for (const auto& s : host::settingsTable()) keys.emplace(s.key);
  return keys;
}

TEST(SettingsBinding, EveryTableKeyIsReadAndEveryReadKeyIsInTheTable) {
  auto used = keysReadBySources();
  std::size_t declared = 0;
  for (const auto& s : host::settingsTable()) {
    if (s.field_default.empty()) continue;
    ++declared;
    used.emplace(s.key);
  }
  ASSERT_GT(declared, 100u);
  const auto table = tableKeys();
  for (const auto& k : table) EXPECT_TRUE(used.count(k)) << k << " is in the table but never read";
  for (const auto& k : used) EXPECT_TRUE(table.count(k)) << k << " is read but not in the table";
}

TEST(SettingsBinding, TheTableIsSortedAndHoldsEveryKeyOnce) {
  const auto table = host::settingsTable();
  for (std::size_t i = 1; i < table.size(); ++i) {
    EXPECT_LT(table[i - 1].key, table[i].key) << table[i].key;
  }
}

// where a library below host/ keeps a default of its own, on purpose; nowhere else
const std::map<std::string_view, const char*> kLibraryDefaults = {
    {"imu.gyro_noise_density", "sim's ImuSpec{} is an ideal sensor"},
    {"imu.gyro_random_walk", "sim's ImuSpec{} is an ideal sensor"},
    {"imu.gyro_bias_sigma", "sim's ImuSpec{} is an ideal sensor"},
    {"imu.acc_noise_density", "sim's ImuSpec{} is an ideal sensor"},
    {"imu.acc_random_walk", "sim's ImuSpec{} is an ideal sensor"},
    {"imu.acc_bias_sigma", "sim's ImuSpec{} is an ideal sensor"},
    {"neat.target_species", "the NEAT library keeps the 2002 paper's fixed threshold"},
};

TEST(SettingsBinding, UsersGetTheStructsDefaultExceptWhereALibraryKeepsItsOwn) {
  for (const auto& s : host::settingsTable()) {
    if (s.field_default.empty()) continue;
    if (kLibraryDefaults.count(s.key)) {
      EXPECT_NE(s.default_value, s.field_default) << s.key << ": drop it from the list";
    } else {
      EXPECT_EQ(s.default_value, s.field_default) << s.key;
    }
  }
}

TEST(SettingsBinding, ADefaultReadsBackAsTheStructsNumber) {
  for (const double v :
       {2.0, 0.1, 8.54858e-6, 1.367773e-7, 1.0 / 3.0, -1e-300, 0.0, 32000.0, 1e100, 1e21}) {
    EXPECT_EQ(std::stod(host::shortestText(v)), v) << host::shortestText(v);
  }
  EXPECT_EQ(host::shortestText(2.0), "2");
  EXPECT_EQ(host::shortestText(8.54858e-6), "8.54858e-6");
  EXPECT_EQ(host::shortestText(1e100), "1e+100");
  // through the whole path: the defaults, read into the struct, are the struct's own
  const sim::AirframeSpec from_config = host::airframeSpecFrom(host::Config());
  const sim::AirframeSpec struct_default{};
  EXPECT_EQ(from_config.mass_kg, struct_default.mass_kg);
  EXPECT_EQ(from_config.thrust_coefficient, struct_default.thrust_coefficient);
  EXPECT_EQ(from_config.torque_coefficient, struct_default.torque_coefficient);
  EXPECT_EQ(from_config.rotor_drag_coefficient, struct_default.rotor_drag_coefficient);
  EXPECT_EQ(from_config.props_out, struct_default.props_out);
}

}  // namespace
