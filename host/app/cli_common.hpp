// Options every subcommand shares (docs/cli.md) and the subcommand entry points.
#pragma once

#include <boost/program_options.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "neatpilot/host/config/config.hpp"

namespace cli {

namespace po = boost::program_options;

struct CommonOptions {
  std::vector<std::string> config_files;
  std::vector<std::string> overrides;
  std::string log_level = "info";
  bool json = false;
  bool help = false;
  std::string sitl_binary;  // --sitl-binary: the sitl.binary setting
};

/// Adds --help, --config, --set, --log-level and --json.
void addCommonOptions(po::options_description& desc, CommonOptions& common);

/// Adds --sitl-binary (for the subcommands that fly or query an FC).
void addSitlOption(po::options_description& desc, CommonOptions& common);
/// How a flying command (fly, evaluate, fc-response) reaches its FC and may use it.
struct FcTargetOptions {
  std::string fc = "loopback";  // --fc: a backend address (host::kFcForms)
  bool provision = false;       // --provision: set a missing ARM range over MSP
  bool props_off = false;       // --props-off: the user says a real FC may arm
  std::uint64_t seed = 1;       // --seed of a one-flight command

  /// What a flight that would arm a real FC without --props-off tells the user (null: may arm).
  const char* armRefusal() const {
    return props_off ? nullptr : "remove the propellers, then run again with --props-off";
  }
};

/// Adds the common options and --fc, --provision, --props-off, --sitl-binary; --seed too where
/// `seed_help` says what the seed decides.
void addFlightOptions(po::options_description& desc, CommonOptions& common, FcTargetOptions& target,
                      const char* seed_help = nullptr);

/// --set's overrides with --sitl-binary's setting last.
std::vector<std::string> overridesOf(const CommonOptions& common);

/// Parses argv of one subcommand; throws host::UsageError with boost's reason.
po::variables_map parse(int argc, char** argv, const po::options_description& desc,
                        const po::positional_options_description* positional = nullptr);

/// Worker threads and build jobs a command accepts: far beyond any core count, yet short of
/// what exhausts a machine's process limit and memory.
inline constexpr int kMaxThreads = 1024;

/// Throws UsageError ("--NAME: must be WHAT") when the user gave option NAME and `ok` is false:
/// a number outside its range is refused, never replaced by the default.
void requireGiven(const po::variables_map& vm, const char* name, bool ok, const char* what);
/// A --seed given as text: decimal digits only, 0 .. 2^64 - 1; anything else is a UsageError.
std::uint64_t parseSeed(const std::string& text);

host::Config setUp(const CommonOptions& common);
/// The log level and format alone (for a command that loads its configuration itself).
void setUpLogging(const CommonOptions& common);

/// With --help: prints the usage and the options, and returns true (the command then ends).
bool helpShown(const CommonOptions& common, const char* usage, const po::options_description& desc);

int runPorts(int argc, char** argv);
int runFcInfo(int argc, char** argv);
int runBench(int argc, char** argv);
int runDumpConfig(int argc, char** argv);
int runFly(int argc, char** argv);
int runTrain(int argc, char** argv);
int runExport(int argc, char** argv);
int runFirmware(int argc, char** argv);
int runVfc(int argc, char** argv);
int runEvaluate(int argc, char** argv);
int runReport(int argc, char** argv);
int runServe(int argc, char** argv);
int runFcResponse(int argc, char** argv);

}  // namespace cli
