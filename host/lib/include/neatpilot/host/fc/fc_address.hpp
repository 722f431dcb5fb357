// The --fc backend names shared by every subcommand.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "neatpilot/host/config/config.hpp"
#include "neatpilot/host/fc/fc_settings.hpp"
#include "neatpilot/msp/client.hpp"
#include "neatpilot/msp/transport/transport.hpp"

namespace host {

struct FcAddress {
  enum class Kind { Loopback, Serial, Tcp, BetaflightSitl, InavSitl };
  Kind kind = Kind::Loopback;
  std::string path;  // Serial
  std::string host;  // Tcp, BetaflightSitl, InavSitl
  std::uint16_t port = 0;
  std::string text;  // as the user wrote it
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The --fc forms, for help texts: one list for every subcommand.
inline constexpr const char* kFcForms =
    "loopback (the virtual FC in process), serial:PATH or tcp:HOST:PORT (INAV HITL, or neatpilot "
    "vfc), betaflight-sitl[:HOST], inav-sitl[:HOST]";

/// `loopback`, `serial:/dev/ttyACM0`, `tcp:HOST:PORT`, `betaflight-sitl[:HOST]`,
/// `inav-sitl[:HOST]`.
/// Throws UsageError saying which forms exist.
FcAddress parseFcAddress(std::string_view text);

/// A comma-separated list of FCs, each as parseFcAddress takes it, for a bench of several:
/// `serial:/dev/ttyACM0,serial:/dev/ttyACM1`. `loopback` stands alone; no FC twice.
std::vector<FcAddress> parseFcList(std::string_view text);

/// fc.model = auto (the default) made definite for the FCs a command flies on or re-flies on:
/// inav when one of `targets` is INAV SITL, betaflight otherwise (a serial or TCP FC may be an
/// INAV board or neatpilot vfc: set fc.model for it). What the run records and a pilot file's
/// profile then name the personality that was flown; a definite fc.model is left as it is.
/// Returns true when it chose.
bool resolveFcModel(Config& config, const std::vector<FcAddress>& targets);

/// Betaflight SITL serves MSP on UART1 = TCP 5761.
inline constexpr std::uint16_t kBetaflightSitlMspPort = 5761;
/// INAV SITL serves MSP on UART1 = TCP 5760 (and UART2 = 5761).
inline constexpr std::uint16_t kInavSitlMspPort = 5760;

/// Opens the MSP byte stream of a serial, TCP or SITL backend (the loopback has none).
std::unique_ptr<msp::Transport> openMspTransport(const FcAddress& address,
                                                 const FcSettings& settings);

}  // namespace host
