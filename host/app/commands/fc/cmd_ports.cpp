#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_common.hpp"
#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/msp/client.hpp"
#include "neatpilot/msp/messages.hpp"
#include "neatpilot/msp/transport/serial_transport.hpp"

namespace cli {
namespace {

std::string hex4(std::uint16_t v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "%04x", v);
  return buf;
}

// one MSP_FC_VARIANT request with a short timeout; the answer or why there was none
std::string probe(const std::string& path, const host::Config& config, bool& is_fc) {
  is_fc = false;
  try {
    msp::SerialTransport port(path, config.getInt("serial.baud"));
    msp::ClientOptions o;
    o.timeout = std::chrono::milliseconds(config.getInt("ports.probe_timeout_ms"));
    o.retries = 0;
    msp::Client client(port, o);
    const auto variant = client.get<msp::FcVariant>();
    is_fc = true;
    return variant.code;
  } catch (const msp::TransportError& e) {
    return std::string("cannot open: ") + e.what();
  } catch (const msp::ClientError&) {
    return "no MSP reply";
  }
}

}  // namespace

int runPorts(int argc, char** argv) {
  CommonOptions common;
  bool do_probe = false;
  std::vector<std::string> extra;
  po::options_description desc("ports options");
  addCommonOptions(desc, common);
  desc.add_options()("probe", po::bool_switch(&do_probe),
                     "ask each port for MSP_FC_VARIANT (sends MSP only)")(
      "port", po::value(&extra)->composing(),
      "also probe this device path (e.g. a pty); repeatable");
  parse(argc, argv, desc);
  if (helpShown(common, "usage: neatpilot ports [--probe] [--port PATH]...", desc)) return 0;
  const auto config = setUp(common);
  auto ports = msp::listSerialPorts();
  for (const auto& p : extra) {
    msp::SerialPortInfo info;
    info.path = p;
    info.transport = "given";
    ports.push_back(info);
  }
  nlohmann::json list = nlohmann::json::array();
  for (const auto& p : ports) {
    nlohmann::json j{{"path", p.path}, {"description", p.description}, {"transport", p.transport}};
    if (p.usb_vid) j["usb_vid_pid"] = hex4(*p.usb_vid) + ":" + hex4(*p.usb_pid);
    if (!p.usb_manufacturer.empty()) j["usb_manufacturer"] = p.usb_manufacturer;
    if (!p.usb_product.empty()) j["usb_product"] = p.usb_product;
    if (!p.usb_serial.empty()) j["usb_serial"] = p.usb_serial;
    if (do_probe) {
      bool is_fc = false;
      j["probe"] = probe(p.path, config, is_fc);
      j["msp_fc"] = is_fc;
    }
    list.push_back(j);
  }
  if (common.json) {
    std::cout << nlohmann::json{{"ports", list}}.dump(2) << "\n";
    return 0;
  }
  if (list.empty()) std::cout << "no serial ports found\n";
  for (const auto& j : list) {
    std::cout << j["path"].get<std::string>();
    if (j.contains("usb_vid_pid")) std::cout << "  " << j["usb_vid_pid"].get<std::string>();
    if (!j["description"].get<std::string>().empty())
      std::cout << "  " << j["description"].get<std::string>();
    if (do_probe) std::cout << "  -> " << j["probe"].get<std::string>();
    std::cout << "\n";
  }
  return 0;
}

}  // namespace cli
