// Runs a program to completion and captures what it printed, for CLI tests.
#pragma once

#include <string>
#include <vector>

namespace nptest {

struct ProcessResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs `argv[0]` with the arguments; stdin is /dev/null. Gives up (kills it) after `timeout_s`.
/// Runs argv[0] (a path) with argv, in `working_dir` when one is given.
ProcessResult runProcess(const std::vector<std::string>& argv, double timeout_s = 60,
                         const std::string& working_dir = "");

/// A program left running while a test talks to it; stopped (SIGTERM, then SIGKILL) on
/// destruction. Its stdout and stderr go to `log_path`.
class BackgroundProcess {
 public:
  BackgroundProcess(const std::vector<std::string>& argv, const std::string& working_dir,
                    const std::string& log_path);
  ~BackgroundProcess();
  BackgroundProcess(const BackgroundProcess&) = delete;
  BackgroundProcess& operator=(const BackgroundProcess&) = delete;
  bool running();
  /// Waits up to `timeout_s` for the program to end; its exit code (128 + signal when killed),
  /// or -1 if it is still running.
  int waitExit(double timeout_s);
  void signal(int sig);

 private:
  int pid_ = -1;
};

/// Waits until something accepts TCP connections on 127.0.0.1:port.
bool waitForTcpPort(int port, double timeout_s);

/// Waits until the file at `path` holds `text` (a program's log says it got that far).
bool waitForFileText(const std::string& path, const std::string& text, double timeout_s);

}  // namespace nptest
