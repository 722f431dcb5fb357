#include <cstdio>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.hpp"

namespace cli {
namespace {

// the JSON type of each host::SettingType, in the enum's order
constexpr const char* kTypeNames[] = {"int", "number", "bool", "string"};
static_assert(std::size(kTypeNames) == static_cast<std::size_t>(host::SettingType::String) + 1);

const char* typeName(host::SettingType t) {
  return kTypeNames[static_cast<std::size_t>(t)];
}

// every setting with its effective value and what the table says of it
nlohmann::json settingsJson(const host::Config& config) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& s : host::settingsTable()) {
    nlohmann::json e{{"value", config.getString(s.key)},
                     {"default", std::string(s.default_value)},
                     {"type", typeName(s.type)},
                     {"help", std::string(s.help)}};
    if (s.type == host::SettingType::Int || s.type == host::SettingType::Double) {
      e["min"] = s.min;
      e["max"] = s.max;
      e["unit"] = std::string(s.unit);
    }
    out[std::string(s.key)] = e;
  }
  return out;
}

std::string tableCell(std::string_view text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c == '\n' ? ' ' : c;
  }
  return out;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// docs/settings.md: the table as a reader looks a key up, one table per section
std::string settingsMarkdown() {
  std::ostringstream out;
  out << "# Settings reference\n\n"
         "Every key that `--config FILE` and `--set section.key=value` accept, with its default, "
         "range and\nunit. Generated from neatpilot's settings table by `neatpilot dump-config "
         "--markdown`;\na test fails when this page and the table differ. `configs/defaults.ini` "
         "holds the same\ndefaults as an INI file.\n";
  std::string section;
  for (const auto& s : host::settingsTable()) {
    const auto dot = s.key.find('.');
    const std::string here(s.key.substr(0, dot));
    if (here != section) {
      section = here;
      out << "\n## " << section << "\n\n| key | default | range | meaning |\n|---|---|---|---|\n";
    }
    std::string range;
    if (s.type == host::SettingType::Int || s.type == host::SettingType::Double) {
      range = number(s.min) + " .. " + number(s.max);
      if (!s.unit.empty()) range += " " + std::string(s.unit);
    } else {
      range = typeName(s.type);
    }
    out << "| `" << s.key.substr(dot + 1) << "` | `" << tableCell(s.default_value) << "` | "
        << tableCell(range) << " | " << tableCell(s.help) << " |\n";
  }
  return out.str();
}

}  // namespace

int runDumpConfig(int argc, char** argv) {
  CommonOptions common;
  bool markdown = false;
  po::options_description desc("dump-config options");
  addCommonOptions(desc, common);
  desc.add_options()("markdown", po::bool_switch(&markdown),
                     "print the settings reference (docs/settings.md) instead");
  parse(argc, argv, desc);
  if (helpShown(
          common,
          "usage: neatpilot dump-config [--config FILE]... [--set section.key=value]... "
          "[--json]\n\n"
          "Prints the effective configuration as INI, every key with its help, range and unit;\n"
          "--json prints each key's value, default, type, range, unit and help as JSON;\n"
          "--markdown prints the defaults as the reference page docs/settings.md.",
          desc))
    return 0;
  if (markdown) {
    std::cout << settingsMarkdown();
    return 0;
  }
  const auto config = setUp(common);
  if (common.json) {
    std::cout << settingsJson(config).dump(2) << "\n";
    return 0;
  }
  std::cout << "# neatpilot effective configuration\n\n" << config.toIni();
  return 0;
}

}  // namespace cli
