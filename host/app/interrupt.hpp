// Ctrl-C, SIGTERM, SIGHUP, SIGQUIT and SIGPIPE as a flag the flight loop polls. A signal handler
// can only reach a global, so this one flag is the process's single piece of global mutable state.
#pragma once

#include <atomic>

namespace cli {

/// Installs the handlers (once) and returns the flag they set.
const std::atomic<bool>& interruptFlag();

}  // namespace cli
