// The options `report`, `serve` and `train --serve` share: which flights the page holds and how
// finely.
#pragma once

#include "cli_common.hpp"
#include "neatpilot/report/report_data.hpp"

namespace cli {

inline void addReportOptions(po::options_description& desc, report::ReportSources& s) {
  desc.add_options()("telemetry", po::value(&s.telemetry_files)->composing(),
                     "a telemetry CSV (fly --telemetry) to replay besides the champions' "
                     "(repeatable)")(
      "telemetry-hz", po::value(&s.telemetry_hz)->default_value(50),
      "telemetry rows kept per second of flight (the files hold 100)")(
      "fc-response", po::value(&s.response_files)->composing(),
      "an fc-response --json file to overlay as step and Bode plots (repeatable)")(
      "title", po::value(&s.title), "the page's title (default: the runs' names)");
}

inline void checkReportOptions(const po::variables_map& vm, const report::ReportSources& s) {
  requireGiven(vm, "telemetry-hz", s.telemetry_hz > 0 && s.telemetry_hz <= 1000,
               "above 0 and at most 1000");
}

/// report's and serve's run directories: --run DIR, repeatable, or given bare.
inline void addRunDirectories(po::options_description& desc,
                              po::positional_options_description& positional,
                              report::ReportSources& s) {
  desc.add_options()("run", po::value(&s.run_dirs)->composing(),
                     "run directory (or give them bare)");
  positional.add("run", -1);
}

/// checkReportOptions, and at least one run directory (or, where `responses_alone`, an
/// fc-response file instead).
inline void checkPageSources(const po::variables_map& vm, const report::ReportSources& s,
                             bool responses_alone = false) {
  checkReportOptions(vm, s);
  if (s.run_dirs.empty() && !(responses_alone && !s.response_files.empty())) {
    throw host::UsageError(responses_alone ? "give at least one run directory or --fc-response"
                                           : "give at least one run directory");
  }
}

}  // namespace cli
