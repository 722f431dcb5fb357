// The live report server for a command: prints where it listens, and flies the champion again
// on the loopback for the page.
#pragma once

#include <atomic>
#include <iostream>

#include "neatpilot/host/evaluation/champion_flight.hpp"
#include "neatpilot/report/live_server.hpp"

namespace cli {

class LiveReport {
 public:
  LiveReport(const report::LiveServerOptions& options, const std::atomic<bool>* stop)
      : server_(options,
                [stop](const std::string& dir) { return host::flyChampionAgain(dir, stop); }) {
    // on stderr (stdout may carry --json) and flushed, so that a script can read the port
    std::cerr << "serving " << server_.url() << std::endl;
  }

 private:
  report::LiveServer server_;
};

}  // namespace cli
