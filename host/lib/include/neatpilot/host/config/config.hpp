// Layered configuration: built-in defaults, then INI files in order, then --set overrides.
// Every key is declared once, with its type, default, range, unit and help: beside the struct
// field it fills (settings_binding.hpp) or, if read one by one, in settings_table.cpp. Loading
// rejects unknown keys and bad values with file and line.
#pragma once

#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace host {

enum class SettingType { Int, Double, Bool, String };

struct SettingSpec {
  std::string_view key;  // "section.name"
  SettingType type = SettingType::String;
  std::string default_value;
  double min = 0;  // numeric types only
  double max = 0;
  std::string_view unit;
  std::string_view help;
  std::string field_default;  // a setting that fills a struct field: the struct's default
};

/// All settings neatpilot knows, sorted by key; built on first use, read-only afterwards.
std::span<const SettingSpec> settingsTable();

/// The shortest text that reads back as exactly `v`, written as people do ("2", "8.54858e-6").
std::string shortestText(double v);

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Config {
 public:
  /// Defaults only.
  Config();
  /// `base` (the defaults unless given), then `files` in order, then `overrides`. Throws
  /// ConfigError naming the file and line (or the --set argument) at fault.
  static Config load(const std::vector<std::string>& files,
                     const std::vector<std::string>& overrides, Config base = Config());

  int getInt(std::string_view key) const;
  double getDouble(std::string_view key) const;
  bool getBool(std::string_view key) const;
  const std::string& getString(std::string_view key) const;

  /// One INI file that reproduces this configuration, each key with its help as a comment.
  std::string toIni() const;

  /// Applies one "section.key=value" (the --set form); `where` names the source in errors.
  void set(std::string_view key, std::string_view value, const std::string& where);
  void mergeIniText(std::string_view text, const std::string& source_name);

 private:
  std::map<std::string, std::string, std::less<>> values_;
};

}  // namespace host
