// The report page served on 127.0.0.1 while a run trains: the page polls /api/status, reloads
// /api/data when a generation has finished and /api/flight when the run has a new champion,
// whose flight the server has flown again (on the caller's flier) the first time it is asked.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "neatpilot/report/report_data.hpp"

namespace report {

/// Flies the champion of a run directory again and returns its telemetry CSV.
using ChampionFlier = std::function<std::string(const std::string& run_dir)>;

struct LiveServerOptions {
  std::string host = "127.0.0.1";
  int port = 0;  // 0: any free port
  ReportSources sources;
  // what one slow or idle client can hold: a worker for this long per read
  int client_read_timeout_s = 3;
};

class LiveServer {
 public:
  /// Listens at once; throws host::UsageError when the port cannot be had.
  LiveServer(LiveServerOptions options, ChampionFlier flier);
  ~LiveServer();
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  int port() const;
  std::string url() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace report
