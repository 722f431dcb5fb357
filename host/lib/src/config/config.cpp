#include "neatpilot/host/config/config.hpp"

#include "neatpilot/host/pilots/pilot_file.hpp"
#include "neatpilot/msp/printable.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "neatpilot/host/config/closest_name.hpp"
#include "neatpilot/host/episode/genome_pilot.hpp"
#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/host/pilots/pilot_file.hpp"
#include "neatpilot/neat/activation.hpp"

namespace host {
namespace {

const SettingSpec* findSpec(std::string_view key) {
  for (const auto& s : settingsTable()) {
    if (s.key == key) return &s;
  }
  return nullptr;
}

std::string_view trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::string knownKeysIn(std::string_view section) {
  std::string out;
  for (const auto& s : settingsTable()) {
    if (s.key.substr(0, s.key.find('.')) != section) continue;
    if (!out.empty()) out += ", ";
    out += s.key.substr(s.key.find('.') + 1);
  }
  return out;
}

std::string formatNumber(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

std::string oneOf(std::string_view value, std::initializer_list<std::string_view> allowed) {
  std::string list;
  for (const auto a : allowed) {
    if (a == value) return {};
    list += (list.empty() ? "" : ", ") + std::string(a);
  }
  return "'" + std::string(value) + "' is not one of " + list;
}

// the string settings with a vocabulary, checked where every value is (file and line), so that
// dump-config and fly refuse what train would
std::string stringProblem(std::string_view key, std::string_view value) {
  if (key == "neat.activation") {
    if (neat::activationFromName(value)) return {};
    return oneOf(value, {"steepened_sigmoid", "sigmoid", "gaussian", "tanh", "relu", "identity"});
  }
  if (key == "fc.mode") return oneOf(value, {"angle", "acro"});
  if (key == "fc.model") return oneOf(value, {"auto", "betaflight", "inav"});
  if (key == "train.crown") return oneOf(value, {"loopback", "reflight"});
  if (key == "neat.propagation") return oneOf(value, {"in_order", "synchronous"});
  if (key == "pilot.yaw") return oneOf(value, {"network", "centred"});
  if (key == "train.aggregate") return oneOf(value, {"mean", "min", "quantile"});
  try {
    if (key == "pilot.extra_inputs") (void)parseExtraInputs(value);
    if (key == "train.fc") (void)parseFcList(value);
    if (key == "train.reflight_fc" && !value.empty()) (void)parseFcList(value);
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

// checks a value against its spec; returns an error text or empty
std::string validate(const SettingSpec& spec, std::string_view value) {
  const std::string range = " (allowed " + formatNumber(spec.min) + " .. " +
                            formatNumber(spec.max) +
                            (spec.unit.empty() ? "" : " " + std::string(spec.unit)) + ")";
  switch (spec.type) {
    case SettingType::Int: {
      long long v = 0;
      const auto [p, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
      if (ec != std::errc() || p != value.data() + value.size())
        return "'" + std::string(value) + "' is not an integer";
      if (static_cast<double>(v) < spec.min || static_cast<double>(v) > spec.max)
        return std::string(value) + " is out of range" + range;
      return {};
    }
    case SettingType::Double: {
      double v = 0;
      const auto [p, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
      if (ec != std::errc() || p != value.data() + value.size() || !std::isfinite(v))
        return "'" + std::string(value) + "' is not a number";
      if (v < spec.min || v > spec.max) return std::string(value) + " is out of range" + range;
      return {};
    }
    case SettingType::Bool:
      if (value != "true" && value != "false")
        return "'" + std::string(value) + "' is not true or false";
      return {};
    case SettingType::String:
      return stringProblem(spec.key, value);
  }
  return {};
}

}  // namespace

Config::Config() {
  for (const auto& s : settingsTable())
    values_.emplace(std::string(s.key), std::string(s.default_value));
}

void Config::set(std::string_view key, std::string_view value, const std::string& where) {
  const SettingSpec* spec = findSpec(key);
  if (!spec) {
    std::vector<std::string_view> keys;
    for (const auto& s : settingsTable()) keys.push_back(s.key);
    if (const auto near = closestName(key, keys)) {
      throw ConfigError(where + ": unknown setting '" + std::string(key) + "'; did you mean '" +
                        *near + "'?");
    }
    const std::string section(key.substr(0, key.find('.')));
    const std::string known = knownKeysIn(section);
    throw ConfigError(where + ": unknown setting '" + std::string(key) + "'" +
                      (known.empty() ? " (no section [" + section + "])"
                                     : " (known in [" + section + "]: " + known + ")"));
  }
  // a terminal would act on them wherever the value is printed
  if (std::any_of(value.begin(), value.end(),
                  [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; })) {
    throw ConfigError(where + ": " + std::string(key) + ": control characters in \"" +
                      msp::printable(value, false) + "\"");
  }
  if (const auto err = validate(*spec, value); !err.empty()) {
    throw ConfigError(where + ": " + std::string(key) + ": " + err);
  }
  values_[std::string(key)] = std::string(value);
}

void Config::mergeIniText(std::string_view text, const std::string& source_name) {
  // editors on some systems start a UTF-8 file with a byte-order mark
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::string section;
  std::size_t line_no = 0;
  std::size_t pos = 0;
  std::map<std::string, std::size_t> seen;  // key -> its line, so that a repeat is not lost
  while (pos <= text.size()) {
    const auto end = text.find('\n', pos);
    const auto raw =
        text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
    pos = end == std::string_view::npos ? text.size() + 1 : end + 1;
    ++line_no;
    const std::string where = source_name + ":" + std::to_string(line_no);
    auto line = trim(raw);
    if (line.empty() || line[0] == '#' || line[0] == ';') continue;
    if (line.front() == '[') {
      if (line.back() != ']') throw ConfigError(where + ": section header lacks ']'");
      section = std::string(trim(line.substr(1, line.size() - 2)));
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string_view::npos) throw ConfigError(where + ": expected 'key = value'");
    if (section.empty()) throw ConfigError(where + ": setting outside any [section]");
    const auto name = trim(line.substr(0, eq));
    auto value = trim(line.substr(eq + 1));
    if (const auto hash = value.find(" #"); hash != std::string_view::npos)
      value = trim(value.substr(0, hash));
    const std::string key = section + "." + std::string(name);
    if (const auto [at, fresh] = seen.emplace(key, line_no); !fresh) {
      throw ConfigError(where + ": " + key + " is set again (first on line " +
                        std::to_string(at->second) + "); keep one");
    }
    set(key, value, where);
  }
}

Config Config::load(const std::vector<std::string>& files,
                    const std::vector<std::string>& overrides, Config base) {
  Config c = std::move(base);
  for (const auto& f : files) {
    // a directory opens as a stream that reads nothing: it would pass as an empty file
    if (std::filesystem::is_directory(f))
      throw ConfigError(f + ": a directory, not a configuration file");
    std::string text;
    try {
      text = readFileText(f, kMaxConfigBytes);
    } catch (const InputTooLarge& e) {
      throw ConfigError(e.what());
    } catch (const std::runtime_error&) {
      throw ConfigError(f + ": cannot open configuration file");
    }
    c.mergeIniText(text, f);
  }
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos) throw ConfigError("--set " + o + ": expected section.key=value");
    c.set(trim(std::string_view(o).substr(0, eq)), trim(std::string_view(o).substr(eq + 1)),
          "--set " + o);
  }
  return c;
}

int Config::getInt(std::string_view key) const {
  return std::stoi(getString(key));
}
double Config::getDouble(std::string_view key) const {
  return std::stod(getString(key));
}
bool Config::getBool(std::string_view key) const {
  return getString(key) == "true";
}

const std::string& Config::getString(std::string_view key) const {
  const auto it = values_.find(key);
  if (it == values_.end())
    throw std::logic_error("setting '" + std::string(key) + "' is not in the table");
  return it->second;
}

std::string Config::toIni() const {
  std::string out;
  std::string section;
  for (const auto& s : settingsTable()) {
    const auto dot = s.key.find('.');
    const std::string sec(s.key.substr(0, dot));
    if (sec != section) {
      out += (section.empty() ? "" : "\n") + std::string("[") + sec + "]\n";
      section = sec;
    }
    out += "# " + std::string(s.help);
    if (s.type == SettingType::Int || s.type == SettingType::Double) {
      out += " [" + formatNumber(s.min) + " .. " + formatNumber(s.max) +
             (s.unit.empty() ? "" : " " + std::string(s.unit)) + "]";
    }
    out +=
        "\n" + std::string(s.key.substr(dot + 1)) + " = " + values_.at(std::string(s.key)) + "\n";
  }
  return out;
}

std::string shortestText(double v) {
  char text[32];
  // without a precision to_chars writes the shortest text that parses back to v
  const auto [end, ec] = std::to_chars(text, text + sizeof text, v);
  if (ec != std::errc()) return std::to_string(v);
  std::string out(text, end);
  // "8.54858e-06" as people write it: 8.54858e-6
  if (const auto e = out.find('e'); e != std::string::npos) {
    const auto digits = out.find_first_not_of("+-", e + 1);
    const auto nonzero = out.find_first_not_of('0', digits);
    if (nonzero != std::string::npos) out.erase(digits, nonzero - digits);
  }
  return out;
}

}  // namespace host
