#include "neatpilot/host/fc/inav_sitl.hpp"

#include <chrono>
#include <cmath>
#include <thread>

#include "neatpilot/hil/backends/fc_backend.hpp"
#include "neatpilot/hil/backends/inav_setup.hpp"
#include "neatpilot/msp/messages.hpp"

namespace host {
namespace {

using clock_type = std::chrono::steady_clock;

// after a reboot the SITL closes its sockets and opens them again
std::unique_ptr<msp::Transport> reconnect(const FcAddress& address, const FcSettings& settings,
                                          double timeout_s, const std::atomic<bool>* stop,
                                          const char* after) {
  const auto deadline = clock_type::now() + std::chrono::duration<double>(timeout_s);
  std::string last;
  while (clock_type::now() < deadline) {
    msp::throwIfStopped(stop, address.text);
    try {
      auto t = openMspTransport(address, settings);
      msp::Client probe(*t, clientOptionsFrom(settings, stop));
      (void)probe.get<msp::FcVariant>();
      return t;
    } catch (const msp::ClientError& e) {
      if (e.kind() == msp::ClientError::Kind::Interrupted) throw;
      last = e.what();
    } catch (const std::exception& e) {
      last = e.what();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  throw msp::TransportError(
      msp::TransportErrorKind::Disconnected,
      address.text + ": no answer " + after + " (" + last +
          "); is INAV SITL running? neatpilot starts one itself with --sitl-binary PATH (or "
          "NEATPILOT_INAV_SITL=PATH)");
}

}  // namespace

std::vector<std::string> prepareInavSitl(const FcAddress& address, const FcSettings& settings,
                                         const std::atomic<bool>* stop) {
  // a SITL just started listens before it answers: give it the time a reboot gets
  auto transport = reconnect(address, settings, 10.0, stop, "within 10 s");
  auto tune = inavTuneFrom(settings);
  // SITL has no GPS port: only the MSP provider keeps the feature HITL's fix needs
  tune.gps_provider_msp = tune.gps;
  std::vector<std::string> changed;
  {
    msp::Client client(*transport, clientOptionsFrom(settings, stop));
    const auto variant = client.get<msp::FcVariant>().code;
    const auto board = client.get<msp::BoardInfo>();
    if (variant != "INAV" || board.board_id != "SITL") {
      throw hil::FcNotReady(address.text + ": expected INAV SITL, found " + variant + " " +
                            board.board_id + "; for a board use --fc serial:PATH or tcp:HOST:PORT");
    }
    const auto have = hil::readInavSetup(client, tune.level.has_value());
    if (have.missing(tune.shared.acro).empty() && have.matches(tune)) return changed;
    changed = hil::provisionInav(client, have, tune);
    client.request(msp::id::kReboot);
  }
  transport.reset();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  auto again = reconnect(address, settings, 20.0, stop, "after the reboot");
  msp::Client client(*again, clientOptionsFrom(settings, stop));
  const auto setup = hil::readInavSetup(client, tune.level.has_value());
  auto after = setup.missing(tune.shared.acro);
  if (!setup.matches(tune))
    after.push_back("the tune it was given (idle, angle limit, level loop)");
  if (!after.empty()) {
    std::string list;
    for (const auto& m : after) list += (list.empty() ? "" : ", ") + m;
    throw hil::FcNotReady(address.text + ": provisioned, but after the reboot it still lacks " +
                          list);
  }
  return changed;
}

}  // namespace host
