// neatpilot: one program, one subcommand per job (DESIGN.md, "Command line").
#include <spdlog/spdlog.h>

#include <csignal>
#include <iostream>
#include <string_view>

#include "cli_common.hpp"
#include "neatpilot/fwexport/firmware_tree.hpp"
#include "neatpilot/fwexport/host_build.hpp"
#include "neatpilot/hil/inav_hitl_backend.hpp"
#include "neatpilot/host/fc_address.hpp"
#include "neatpilot/msp/client.hpp"
#include "neatpilot/msp/transport.hpp"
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
    // one-line reason on stderr; 2 = the input was wrong, 1 = the world was (FC, port, I/O)
    try {
      const int status = s.run(argc - 1, argv + 1);
      // results that never reached stdout (a full disk, a closed pipe) are a failure
      std::cout.flush();
      if (!std::cout) {
        std::cerr << "neatpilot " << name << ": writing the results to stdout failed\n";
        return 1;
      }
      return status;
    } catch (const host::UsageError& e) {
      std::cerr << "neatpilot " << name << ": " << e.what() << "\n";
      return 2;
    } catch (const host::ConfigError& e) {
      std::cerr << "neatpilot " << name << ": " << e.what() << "\n";
      return 2;
    } catch (const fwexport::TreeError& e) {
      std::cerr << "neatpilot " << name << ": " << e.what() << "\n";
      return 1;
    } catch (const fwexport::BuildError& e) {
      std::cerr << "neatpilot " << name << ": " << e.what() << "\n";
      return 1;
    } catch (const neat::FormatError& e) {
      std::cerr << "neatpilot " << name << ": " << e.what() << "\n";
      return 2;
    } catch (const msp::TransportError& e) {
      std::cerr << "neatpilot " << name << ": " << e.what() << "\n";
      return 1;
    } catch (const hil::FcNotReady& e) {
      std::cerr << "neatpilot " << name << ": " << e.what() << "\n";
      return 1;
    } catch (const msp::ClientError& e) {
      std::cerr << "neatpilot " << name << ": " << e.what() << "\n";
      return e.kind() == msp::ClientError::Kind::Interrupted ? 130 : 1;
    } catch (const std::exception& e) {
      std::cerr << "neatpilot " << name << ": " << e.what() << "\n";
      return 1;
    }
  }
  std::cerr << "neatpilot: unknown subcommand '" << name << "'\n";
  usage(std::cerr);
  return 2;
}
