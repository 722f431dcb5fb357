#include <spdlog/spdlog.h>

#include <iostream>

#include "cli_common.hpp"
#include "neatpilot/host/bench_msp.hpp"
#include "neatpilot/host/machine_info.hpp"

namespace cli {

int runBench(int argc, char** argv) {
  CommonOptions common;
  bool quick = false;
  po::options_description desc("bench options");
  addCommonOptions(desc, common);
  desc.add_options()("quick", po::bool_switch(&quick),
                     "a short pass (a tenth of the work) for smoke tests");
  parse(argc, argv, desc);
  if (common.help) {
    printHelp(
        "usage: neatpilot bench [--quick]\n\nPrints one JSON object; units are in the key names.",
        desc);
    return 0;
  }
  const auto config = setUp(common);
  auto frames = static_cast<std::uint64_t>(config.getInt("bench.msp_frames"));
  if (quick) frames = std::max<std::uint64_t>(frames / 10, 1000);
  spdlog::info("bench: MSP codec, {} frames per pass", frames);
  nlohmann::json out;
  out["machine"] = host::machineInfo();
  out.update(host::toJson(host::benchMsp(frames)));
  std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace cli
