#include "neatpilot/host/fc/fc_address.hpp"

#include <algorithm>
#include <charconv>

#include "neatpilot/msp/transport/serial_transport.hpp"
#include "neatpilot/msp/transport/tcp_transport.hpp"

namespace host {
namespace {

constexpr std::string_view kForms =
    "use loopback, serial:/dev/ttyACM0, tcp:HOST:PORT, betaflight-sitl[:HOST] or "
    "inav-sitl[:HOST]";

std::uint16_t parsePort(std::string_view s, std::string_view whole) {
  unsigned v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || v == 0 || v > 65535) {
    throw UsageError("--fc " + std::string(whole) + ": '" + std::string(s) + "' is not a TCP port");
  }
  return static_cast<std::uint16_t>(v);
}

}  // namespace

FcAddress parseFcAddress(std::string_view text) {
  FcAddress a;
  a.text = std::string(text);
  if (text.find(',') != std::string_view::npos) {
    throw UsageError("--fc " + a.text +
                     ": a list of FCs is a bench for train; this command flies on one");
  }
  if (text == "loopback") {
    a.kind = FcAddress::Kind::Loopback;
  } else if (text.starts_with("serial:")) {
    a.kind = FcAddress::Kind::Serial;
    a.path = std::string(text.substr(7));
    if (a.path.empty())
      throw UsageError("--fc serial: needs a device path, e.g. serial:/dev/ttyACM0");
  } else if (text.starts_with("tcp:")) {
    a.kind = FcAddress::Kind::Tcp;
    const auto rest = text.substr(4);
    const auto colon = rest.rfind(':');
    if (colon == std::string_view::npos || colon == 0) {
      throw UsageError("--fc " + a.text + ": expected tcp:HOST:PORT, e.g. tcp:127.0.0.1:5761");
    }
    a.host = std::string(rest.substr(0, colon));
    a.port = parsePort(rest.substr(colon + 1), text);
  } else if (text == "betaflight-sitl" || text.starts_with("betaflight-sitl:")) {
    a.kind = FcAddress::Kind::BetaflightSitl;
    a.host = text.size() > 16 ? std::string(text.substr(16)) : "127.0.0.1";
    if (a.host.empty()) a.host = "127.0.0.1";
    a.port = kBetaflightSitlMspPort;
  } else if (text == "inav-sitl" || text.starts_with("inav-sitl:")) {
    a.kind = FcAddress::Kind::InavSitl;
    a.host = text.size() > 10 ? std::string(text.substr(10)) : "127.0.0.1";
    if (a.host.empty()) a.host = "127.0.0.1";
    a.port = kInavSitlMspPort;
  } else {
    throw UsageError("--fc " + a.text + ": unknown backend; " + std::string(kForms));
  }
  return a;
}

std::vector<FcAddress> parseFcList(std::string_view text) {
  std::vector<FcAddress> list;
  for (std::size_t begin = 0;;) {
    const auto comma = text.find(',', begin);
    const auto item =
        text.substr(begin, comma == std::string_view::npos ? text.npos : comma - begin);
    if (item.empty()) {
      throw UsageError("--fc " + std::string(text) + ": an empty entry in the list");
    }
    list.push_back(parseFcAddress(item));
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (list.size() > 1 && list[i].kind == FcAddress::Kind::Loopback) {
      throw UsageError("--fc " + std::string(text) +
                       ": loopback stands alone (its workers are --threads); list only FCs "
                       "outside this process");
    }
    for (std::size_t j = 0; j < i; ++j) {
      const bool same = list[i].kind == list[j].kind && list[i].path == list[j].path &&
                        list[i].host == list[j].host && list[i].port == list[j].port;
      if (same) {
        throw UsageError("--fc " + std::string(text) + ": " + list[i].text +
                         " is listed twice; one episode at a time flies on each FC");
      }
    }
  }
  return list;
}

std::unique_ptr<msp::Transport> openMspTransport(const FcAddress& address,
                                                 const FcSettings& settings) {
  switch (address.kind) {
    case FcAddress::Kind::Serial:
      return std::make_unique<msp::SerialTransport>(address.path, settings.serial_baud);
    case FcAddress::Kind::Tcp:
      return std::make_unique<msp::TcpTransport>(address.host, address.port);
    case FcAddress::Kind::BetaflightSitl:
    case FcAddress::Kind::InavSitl:
      try {
        return std::make_unique<msp::TcpTransport>(address.host, address.port);
      } catch (const msp::TransportError& e) {
        const bool bf = address.kind == FcAddress::Kind::BetaflightSitl;
        throw msp::TransportError(
            e.kind(), std::string(e.what()) + "; neatpilot starts the SITL itself " +
                          "with --sitl-binary PATH (or " +
                          (bf ? "NEATPILOT_BETAFLIGHT_SITL" : "NEATPILOT_INAV_SITL") + "=PATH)");
      }
    case FcAddress::Kind::Loopback:
      break;
  }
  throw UsageError(
      "--fc loopback is the in-process virtual FC and has no MSP port to open; "
      "give serial:PATH, tcp:HOST:PORT, betaflight-sitl or inav-sitl");
}

bool resolveFcModel(Config& config, const std::vector<FcAddress>& targets) {
  if (config.getString("fc.model") != "auto") return false;
  const bool inav = std::any_of(targets.begin(), targets.end(), [](const FcAddress& a) {
    return a.kind == FcAddress::Kind::InavSitl;
  });
  config.set("fc.model", inav ? "inav" : "betaflight",
             inav ? "fc.model = auto, the target being INAV SITL" : "fc.model = auto");
  return true;
}

}  // namespace host
