#include "interrupt.hpp"

#include <csignal>

namespace cli {
namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void onSignal(int) {
  g_interrupted.store(true);
}

}  // namespace

const std::atomic<bool>& interruptFlag() {
  static const bool installed = [] {
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    // a closed terminal or a dropped ssh session (SIGHUP), kill (SIGTERM), Ctrl-\ (SIGQUIT) and
    // a reader that went away (SIGPIPE) all end a flight the way Ctrl-C does: disarmed, out of
    // HITL, telemetry kept
    for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE}) sigaction(sig, &sa, nullptr);
    return true;
  }();
  (void)installed;
  return g_interrupted;
}

}  // namespace cli
