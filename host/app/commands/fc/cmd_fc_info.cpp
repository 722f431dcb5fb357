#include <spdlog/spdlog.h>

#include <iostream>

#include "cli_common.hpp"
#include "interrupt.hpp"
#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/host/fc/fc_info.hpp"
#include "neatpilot/host/fc/managed_sitl.hpp"

namespace cli {

namespace {
constexpr int kTcpQueryAttempts = 8;  // each waits its reply time-out and retries (~6 s in all)
}  // namespace

int runFcInfo(int argc, char** argv) {
  CommonOptions common;
  std::string fc;
  po::options_description desc("fc-info options");
  addCommonOptions(desc, common);
  addSitlOption(desc, common);
  desc.add_options()("fc", po::value(&fc), host::kFcForms);
  parse(argc, argv, desc);
  if (helpShown(common,
                "usage: neatpilot fc-info --fc BACKEND [--json]\n\n"
                "Asks an FC over MSP who it is and what blocks arming. Sends MSP requests only.",
                desc))
    return 0;
  const auto config = setUp(common);
  if (fc.empty())
    throw host::UsageError(
        "--fc is required, e.g. --fc serial:/dev/ttyACM0 or --fc tcp:127.0.0.1:5761");
  const auto address = host::parseFcAddress(fc);
  const auto settings = host::fcSettingsFrom(config);
  std::unique_ptr<host::ManagedSitl> sitl;
  if (const auto managed = host::managedSitlFor(address, settings, &interruptFlag())) {
    sitl = std::make_unique<host::ManagedSitl>(*managed);
  }
  auto transport = host::openMspTransport(address, settings);
  msp::Client client(*transport, host::clientOptionsFrom(settings, &interruptFlag()));
  host::FcInfo info;
  // a SITL or vfc device that has just opened its port answers MSP once its start-up is done,
  // which takes seconds on a loaded machine; a serial port answers at once or not at all
  const bool serial = address.kind == host::FcAddress::Kind::Serial;
  const int attempts = serial ? 1 : kTcpQueryAttempts;
  for (int attempt = 1;; ++attempt) {
    try {
      info = host::queryFcInfo(client);
      break;
    } catch (const msp::ClientError& e) {
      if (e.kind() != msp::ClientError::Kind::Timeout) throw;
      if (attempt < attempts) continue;
      // the baud rate is a question for a serial port only
      throw msp::ClientError(
          e.kind(),
          std::string(e.what()) +
              (serial ? "; is it an FC with MSP on this port, and is the baud rate right?"
                      : "; is it an FC serving MSP there, and is no other client using it?"));
    }
  }
  if (common.json) {
    std::cout << host::toJson(info).dump(2) << "\n";
  } else {
    std::cout << host::toText(info);
  }
  return 0;
}

}  // namespace cli
