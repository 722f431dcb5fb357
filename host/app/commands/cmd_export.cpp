#include <spdlog/spdlog.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/host/pilots/export_pilot.hpp"
#include "pilots/pilot_config.hpp"

namespace cli {

int runExport(int argc, char** argv) {
  CommonOptions common;
  std::string genome, out, format = "c99";
  bool no_cortex_m = false;
  ProfileOptions profile;
  po::options_description desc("export options");
  addCommonOptions(desc, common);
  addProfileOptions(desc, profile);
  desc.add_options()("genome", po::value(&genome), "a champion.json (positional)")(
      "out", po::value(&out), "directory for the generated code and its report")(
      "format", po::value(&format)->default_value("c99"),
      "c99: integer-only C99 (the one format so far)")(
      "no-cortex-m", po::bool_switch(&no_cortex_m),
      "skip the Cortex-M4 build and QEMU run even when the tools are installed");
  po::positional_options_description pos;
  pos.add("genome", 1);
  parse(argc, argv, desc, &pos);
  if (helpShown(
          common,
          "usage: neatpilot export GENOME --out DIR [--format c99] [--config FILE]\n\n"
          "GENOME is a champion.json of train. The recorded flight that checks the export flies\n"
          "the profile the champion carries (--config and --set override it, each override\n"
          "printed); the export's pilot.json records the profile it was made for.",
          desc))
    return 0;
  if (genome.empty() || out.empty()) throw host::UsageError("give GENOME and --out DIR");
  if (format != "c99") throw host::UsageError("--format " + format + ": only c99 exists");
  const auto config = setUpForPilot(common, profile, genome);
  const auto pilot = host::readPilotFile(genome);
  spdlog::info("export: genome {} (generation {}) to {}", pilot.genome.id, pilot.generation, out);
  const auto r = host::exportPilot(pilot, config, out, !no_cortex_m);
  if (common.json) {
    std::cout << r.dump(2) << "\n";
    return 0;
  }
  std::cout << "network    " << r["hidden_nodes"] << " hidden nodes, " << r["connections"]
            << " connections" << (r["recurrent"].get<bool>() ? ", recurrent" : "") << "\n"
            << "per step   " << r["multiply_accumulates_per_step"] << " multiply-accumulates, "
            << r["activations_per_step"] << " activations\n"
            << "size       ~" << r["flash_bytes_host_estimate"] << " B flash, " << r["state_bytes"]
            << " B state (host estimate)\n"
            << "error      worst " << r["worst_error_us_vectors"].get<double>() << " us on "
            << r["vector_steps"] << " test vectors, " << r["worst_error_us_flight"].get<double>()
            << " us over a " << r["flight_steps"] << "-step recorded flight\n";
  if (r.contains("cortex_m4_ran") && r["cortex_m4_ran"].get<bool>()) {
    std::cout << "cortex-m4  " << r["cortex_m4_flash_bytes"] << " B flash, "
              << r["cortex_m4_ram_bytes"] << " B RAM, "
              << r["cortex_m4_instructions_per_step"].get<double>() << " instructions/step, "
              << (r["cortex_m4_bit_identical"].get<bool>() ? "bit-identical to the host build"
                                                           : "DIFFERS from the host build")
              << " (QEMU mps2-an386)\n";
  } else if (r.contains("cortex_m4_skipped")) {
    std::cout << "cortex-m4  skipped: " << r["cortex_m4_skipped"].get<std::string>() << "\n";
  }
  std::cout << "written    " << out << "/np_net.c, np_net.h, np_net_test.c, report.json\n";
  if (r.contains("cortex_m4_bit_identical") && !r["cortex_m4_bit_identical"].get<bool>()) return 1;
  return 0;
}

}  // namespace cli
