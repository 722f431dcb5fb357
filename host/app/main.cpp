// neatpilot: one program, one subcommand per job (docs/cli.md).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <csignal>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string_view>

#include "cli_common.hpp"
#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/host/pilots/pilot_file.hpp"
#include "neatpilot/msp/client.hpp"
#include "neatpilot/msp/printable.hpp"
#include "neatpilot/neat/genome_json.hpp"

namespace {

struct Subcommand {
  std::string_view name;
  int (*run)(int, char**);
  std::string_view summary;
};

constexpr Subcommand kSubcommands[] = {
    {"train", cli::runTrain, "evolve pilots with NEAT; writes a run directory, resumes one"},
    {"fc-info", cli::runFcInfo,
     "identify an FC over MSP: firmware, board, sensors, arming blockers"},
    {"export", cli::runExport, "generate fixed-point C for an evolved pilot and verify it"},
    {"firmware", cli::runFirmware,
     "build an exported pilot into a Betaflight or INAV checkout (patch, build, sizes, revert)"},
    {"evaluate", cli::runEvaluate,
     "fly one pilot over many fresh episodes (and sweeps); prints a robustness table"},
    {"fly", cli::runFly, "fly one pilot against one FC backend; prints the flight summary"},
    {"fc-response", cli::runFcResponse,
     "fly a standard stick programme and measure the FC's step and frequency response"},
    {"vfc", cli::runVfc,
     "run the virtual FC as an MSP device: --pty prints its path, --tcp PORT listens"},
    {"ports", cli::runPorts, "list serial ports, optionally probe each for an MSP FC"},
    {"bench", cli::runBench, "measure throughput and print JSON"},
    {"report", cli::runReport,
     "write one HTML page of run directories: figures, network, flight, 3-D replay"},
    {"serve", cli::runServe, "serve the report page on 127.0.0.1, following runs as they train"},
    {"dump-config", cli::runDumpConfig,
     "print the effective configuration as INI, with every key documented"},
};

void usage(std::ostream& out) {
  out << "usage: neatpilot <subcommand> [options]   (neatpilot <subcommand> --help for its "
         "options; neatpilot --version)\n\n";
  for (const auto& s : kSubcommands) {
    out << "  " << s.name << std::string(14 - s.name.size(), ' ') << s.summary << "\n";
  }
}

// The one map from an error to the exit code: 2 the input was wrong (arguments, configuration,
// a pilot or checkpoint file), 130 the user stopped a wait, 1 the world failed (the FC, the port,
// the firmware tree or its build, the disk).
int exitCodeFor(const std::exception& e) {
  const bool bad_input =
      dynamic_cast<const host::UsageError*>(&e) || dynamic_cast<const host::ConfigError*>(&e) ||
      dynamic_cast<const neat::FormatError*>(&e) || dynamic_cast<const host::InputTooLarge*>(&e);
  if (bad_input) return 2;
  if (const auto* client = dynamic_cast<const msp::ClientError*>(&e)) {
    return client->kind() == msp::ClientError::Kind::Interrupted ? 130 : 1;
  }
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  // past a file-size limit a write then fails (EFBIG) and is reported with the file's name, as on
  // a full disk, instead of the process dying with no word
  std::signal(SIGXFSZ, SIG_IGN);
  if (argc < 2) {
    usage(std::cerr);
    return 2;
  }
  const std::string_view name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    usage(std::cout);
    return 0;
  }
  if (name == "--version" || name == "version") {
    const std::string_view commit = NEATPILOT_COMMIT;
    std::cout << "neatpilot " << NEATPILOT_VERSION << " (commit "
              << (commit.empty() ? "unknown" : commit) << ", " << NEATPILOT_BUILD_TYPE
              << " build)\n";
    return 0;
  }
  for (const auto& s : kSubcommands) {
    if (s.name != name) continue;
    // a --json run prints JSON on every ending, an error too, so that a script always reads one
    const bool json = std::any_of(argv + 2, argv + argc,
                                  [](const char* a) { return std::string_view(a) == "--json"; });
    const auto fail = [&](const std::exception& e, int code) {
      // a message may quote what came from outside: an FC's strings, a setting, a file name
      std::cerr << "neatpilot " << name << ": " << msp::printable(e.what()) << "\n";
      if (json) {
        const nlohmann::json j{{"end", "error"}, {"error", e.what()}, {"exit_code", code}};
        std::cout << j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
      }
      return code;
    };
    // one-line reason on stderr, and the exit code its kind calls for
    try {
      const int status = s.run(argc - 1, argv + 1);
      // results that never reached stdout (a full disk, a closed pipe) are a failure
      std::cout.flush();
      if (!std::cout) {
        std::cerr << "neatpilot " << name << ": writing the results to stdout failed\n";
        return 1;
      }
      return status;
    } catch (const std::exception& e) {
      return fail(e, exitCodeFor(e));
    }
  }
  std::cerr << "neatpilot: unknown subcommand '" << name << "'\n";
  usage(std::cerr);
  return 2;
}
