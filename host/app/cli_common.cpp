#include "cli_common.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <iostream>

#include "neatpilot/host/config/closest_name.hpp"
#include "neatpilot/host/fc/fc_address.hpp"

namespace cli {

void addCommonOptions(po::options_description& desc, CommonOptions& c) {
  desc.add_options()("help,h", po::bool_switch(&c.help), "show this help")(
      "config", po::value(&c.config_files)->composing(),
      "INI file; repeatable, later files override earlier ones")(
      "set", po::value(&c.overrides)->composing(), "override one setting: section.key=value")(
      "log-level", po::value(&c.log_level)->default_value("info"),
      "trace, debug, info, warn, error or off")("json", po::bool_switch(&c.json),
                                                "print a machine-readable summary");
}

void addSitlOption(po::options_description& desc, CommonOptions& c) {
  desc.add_options()("sitl-binary", po::value(&c.sitl_binary),
                     "a Betaflight or INAV SITL binary: --fc betaflight-sitl / inav-sitl then "
                     "starts it in a fresh directory and stops it at the end (sitl.binary)");
}

void addFlightOptions(po::options_description& desc, CommonOptions& common, FcTargetOptions& t,
                      const char* seed_help) {
  addCommonOptions(desc, common);
  addSitlOption(desc, common);
  desc.add_options()("fc", po::value(&t.fc)->default_value("loopback"), host::kFcForms)(
      "provision", po::bool_switch(&t.provision), "set a missing ARM range on the FC over MSP")(
      "props-off", po::bool_switch(&t.props_off),
      "confirm the propellers are off: needed to arm a real FC");
  if (!seed_help) return;
  // read as text: episode seeds span all 64 bits, and the number parser would wrap "-1"
  desc.add_options()("seed",
                     po::value<std::string>()->default_value("1")->notifier(
                         [&t](const std::string& text) { t.seed = parseSeed(text); }),
                     seed_help);
}

std::vector<std::string> overridesOf(const CommonOptions& c) {
  auto out = c.overrides;
  if (!c.sitl_binary.empty()) out.push_back("sitl.binary=" + c.sitl_binary);
  return out;
}

po::variables_map parse(int argc, char** argv, const po::options_description& desc,
                        const po::positional_options_description* positional) {
  po::variables_map vm;
  try {
    // with no positional options declared, a stray word is an error, not silently dropped
    static const po::positional_options_description kNone;
    auto parser = po::command_line_parser(argc, argv).options(desc);
    parser.positional(positional ? *positional : kNone);
    po::store(parser.run(), vm);
    po::notify(vm);
  } catch (const po::unknown_option& e) {
    // "did you mean": the nearest of this subcommand's own flags
    std::vector<std::string> names;
    for (const auto& o : desc.options()) names.push_back("--" + o->long_name());
    const std::vector<std::string_view> views(names.begin(), names.end());
    const auto near = host::closestName(e.get_option_name(), views);
    throw host::UsageError(std::string(e.what()) + (near ? "; did you mean " + *near + "?" : ""));
  } catch (const po::error& e) {
    throw host::UsageError(e.what());
  }
  return vm;
}

void requireGiven(const po::variables_map& vm, const char* name, bool ok, const char* what) {
  if (vm.count(name) && !vm[name].defaulted() && !ok) {
    throw host::UsageError(std::string("--") + name + ": must be " + what);
  }
}

std::uint64_t parseSeed(const std::string& text) {
  const bool digits =
      !text.empty() && text.size() <= 20 &&
      std::all_of(text.begin(), text.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
  if (digits) {
    errno = 0;
    char* end = nullptr;
    const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
    if (errno == 0 && end == text.c_str() + text.size()) return static_cast<std::uint64_t>(v);
  }
  throw host::UsageError("--seed: must be a whole number from 0 to 18446744073709551615, not '" +
                         text + "'");
}

void setUpLogging(const CommonOptions& c) {
  const auto level = spdlog::level::from_str(c.log_level);
  if (level == spdlog::level::off && c.log_level != "off") {
    throw host::UsageError("--log-level " + c.log_level +
                           ": use trace, debug, info, warn, error or off");
  }
  // logs go to stderr so that --json output on stdout stays parseable
  auto logger = spdlog::stderr_color_mt("neatpilot");
  logger->set_level(level);
  logger->set_pattern("%H:%M:%S.%e %^%l%$ %v");
  spdlog::set_default_logger(logger);
}

host::Config setUp(const CommonOptions& c) {
  setUpLogging(c);
  return host::Config::load(c.config_files, overridesOf(c));
}

bool helpShown(const CommonOptions& common, const char* usage,
               const po::options_description& desc) {
  if (common.help) std::cout << usage << "\n\n" << desc << "\n";
  return common.help;
}

}  // namespace cli
