#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"

namespace cli {
namespace {

const char* typeName(host::SettingType t) {
  switch (t) {
    case host::SettingType::Int:
      return "int";
    case host::SettingType::Double:
      return "number";
    case host::SettingType::Bool:
      return "bool";
    case host::SettingType::String:
      return "string";
  }
  return "string";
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

}  // namespace

int runDumpConfig(int argc, char** argv) {
  CommonOptions common;
  po::options_description desc("dump-config options");
  addCommonOptions(desc, common);
  parse(argc, argv, desc);
  if (common.help) {
    printHelp(
        "usage: neatpilot dump-config [--config FILE]... [--set section.key=value]... [--json]\n\n"
        "Prints the effective configuration as INI, every key with its help, range and unit;\n"
        "--json prints each key's value, default, type, range, unit and help as JSON.",
        desc);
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
