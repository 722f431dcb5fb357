#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/host/pilots/pilot_file.hpp"
#include "neatpilot/report/report_page.hpp"
#include "report_options.hpp"

namespace cli {

int runReport(int argc, char** argv) {
  CommonOptions common;
  report::ReportSources sources;
  std::string out;
  po::options_description desc("report options");
  addCommonOptions(desc, common);
  addReportOptions(desc, sources);
  desc.add_options()("out,o", po::value(&out), "the HTML file to write (default: DIR/report.html)");
  po::positional_options_description positional;
  addRunDirectories(desc, positional, sources);
  const auto vm = parse(argc, argv, desc, &positional);
  if (helpShown(
          common,
          "usage: neatpilot report DIR [DIR...] [-o FILE.html] [--telemetry FILE.csv]\n"
          "                        [--fc-response FILE.json ...]\n"
          "  one page for any number of run directories: their runs overlaid where they differ\n"
          "  only in the seed, each run's figures, network and flight, and a 3-D replay; and\n"
          "  fc-response --json files overlaid as step and Bode plots (alone, or with runs)",
          desc))
    return 0;
  setUp(common);
  checkPageSources(vm, sources, true);
  if (out.empty()) {
    out = sources.run_dirs.empty()
              ? std::filesystem::path(sources.response_files.front())
                    .replace_extension(".html")
                    .string()
              : (std::filesystem::path(sources.run_dirs.front()) / "report.html").string();
  }
  const auto data = report::reportJson(sources, false);
  host::writeFileAtomically(out, report::renderPage(data));
  if (common.json) {
    std::cout << nlohmann::json{{"out", out},
                                {"runs", sources.run_dirs.size()},
                                {"fc_responses", sources.response_files.size()}}
                     .dump(2)
              << "\n";
  } else {
    const auto plural = [](std::size_t n, const char* what) {
      return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
    };
    std::cout << "wrote " << out << " (" << plural(sources.run_dirs.size(), "run")
              << (sources.response_files.empty()
                      ? ""
                      : ", " + plural(sources.response_files.size(), "FC response"))
              << ")\n";
  }
  return 0;
}

}  // namespace cli
