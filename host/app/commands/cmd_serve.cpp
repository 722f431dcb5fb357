#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cli_common.hpp"
#include "interrupt.hpp"
#include "live_report.hpp"
#include "neatpilot/host/fc/fc_address.hpp"
#include "report_options.hpp"

namespace cli {

int runServe(int argc, char** argv) {
  CommonOptions common;
  report::LiveServerOptions options;
  po::options_description desc("serve options");
  addCommonOptions(desc, common);
  addReportOptions(desc, options.sources);
  desc.add_options()("port", po::value(&options.port)->default_value(8080),
                     "port on 127.0.0.1 (0: any free port)");
  po::positional_options_description positional;
  addRunDirectories(desc, positional, options.sources);
  const auto vm = parse(argc, argv, desc, &positional);
  if (helpShown(common,
                "usage: neatpilot serve DIR [DIR...] [--port N]\n"
                "  the report page on 127.0.0.1, following the runs as they train (Ctrl-C ends it)",
                desc))
    return 0;
  setUp(common);
  checkPageSources(vm, options.sources);
  requireGiven(vm, "port", options.port >= 0 && options.port <= 65535, "0 .. 65535");
  // a directory may wait for its run (serve first, train after); one that holds something else
  // is refused now rather than on the page
  for (const auto& dir : options.sources.run_dirs) {
    if (!std::filesystem::is_directory(dir)) throw host::UsageError(dir + ": no such directory");
    if (report::generationsWritten(dir) > 0) report::runJson(dir, 1);
  }
  const auto& stop = interruptFlag();
  LiveReport live(options, &stop);
  while (!stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  return 130;
}

}  // namespace cli
