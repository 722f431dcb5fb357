// Runs the tools an export needs (the C compiler, size, QEMU) from an argument vector: no shell
// ever sees a file name, so a directory called `x'$(...)'` is only a strange directory.
#pragma once

#include <string>
#include <vector>

namespace fwexport {

/// Runs argv[0] (looked up on PATH) with the arguments, stdin from /dev/null, and waits up to
/// `timeout_s` (then kills it). Returns its exit status (-1 when it could not start, was killed
/// or timed out); what it wrote to stdout and stderr goes to `log`.
int runProgram(const std::vector<std::string>& argv, std::string& log, double timeout_s = 300);

/// Whether `tool` names an executable file in a PATH directory.
bool onPath(const std::string& tool);

}  // namespace fwexport
