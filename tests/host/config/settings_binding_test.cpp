// The settings table is the one source of settings: every key in it is read by some part of
// neatpilot, every key the sources read is in it, and every field bound by member pointer starts
// from the table's default, so no struct default can quietly disagree with what users get.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "neatpilot/host/config/config.hpp"
#include "neatpilot/host/config/settings_binding.hpp"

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
  const auto bound = host::allBoundDefaults();
  ASSERT_GT(bound.size(), 100u);
  for (const auto& b : bound) used.emplace(b.key);
  const auto table = tableKeys();
  for (const auto& k : table) EXPECT_TRUE(used.count(k)) << k << " is in the table but never read";
  for (const auto& k : used) EXPECT_TRUE(table.count(k)) << k << " is read but not in the table";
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

TEST(SettingsBinding, EveryBoundFieldStartsFromTheTablesDefault) {
  const host::Config defaults;
  const auto table = host::settingsTable();
  for (const auto& b : host::allBoundDefaults()) {
    const auto it = std::find_if(table.begin(), table.end(),
                                 [&](const host::SettingSpec& s) { return s.key == b.key; });
    ASSERT_NE(it, table.end()) << b.key;
    double expected = 0;
    switch (it->type) {
      case host::SettingType::Double:
        expected = defaults.getDouble(b.key);
        break;
      case host::SettingType::Int:
        expected = defaults.getInt(b.key);
        break;
      case host::SettingType::Bool:
        expected = defaults.getBool(b.key) ? 1 : 0;
        break;
      case host::SettingType::String:
        FAIL() << b.key << " is a string; strings are not bound by member pointer";
    }
    const bool same =
        std::abs(b.struct_default - expected) <= 1e-12 * std::max(1.0, std::abs(expected));
    if (const auto lib = kLibraryDefaults.find(b.key); lib != kLibraryDefaults.end()) {
      EXPECT_FALSE(same) << b.key << " now agrees with the table: drop it from the list ("
                         << lib->second << ")";
    } else {
      EXPECT_TRUE(same) << b.key << ": the struct says " << b.struct_default << ", the table "
                        << expected;
    }
  }
}

}  // namespace
