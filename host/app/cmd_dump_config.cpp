#include <iostream>

#include "cli_common.hpp"

namespace cli {

int runDumpConfig(int argc, char** argv) {
  CommonOptions common;
  po::options_description desc("dump-config options");
  addCommonOptions(desc, common);
  parse(argc, argv, desc);
  if (common.help) {
    printHelp("usage: neatpilot dump-config [--config FILE]... [--set section.key=value]...", desc);
    return 0;
  }
  std::cout << "# neatpilot effective configuration\n\n" << setUp(common).toIni();
  return 0;
}

}  // namespace cli
