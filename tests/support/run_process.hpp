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
ProcessResult runProcess(const std::vector<std::string>& argv, double timeout_s = 60);

}  // namespace nptest
