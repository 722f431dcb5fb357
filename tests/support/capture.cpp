#include "capture.hpp"

#include <fstream>
#include <stdexcept>

namespace nptest {

std::vector<std::uint8_t> fromHex(const std::string& hex) {
  std::vector<std::uint8_t> out;
  std::string digits;
  for (char c : hex) {
    if (std::isxdigit(static_cast<unsigned char>(c))) digits.push_back(c);
  }
  for (std::size_t i = 0; i + 1 < digits.size(); i += 2) {
    out.push_back(static_cast<std::uint8_t>(std::stoul(digits.substr(i, 2), nullptr, 16)));
  }
  return out;
}

std::vector<CapturedExchange> loadBetaflightCapture() {
  const std::string path = std::string(NEATPILOT_TESTDATA_DIR) + "/betaflight_sitl_msp_capture.txt";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::vector<CapturedExchange> all;
  std::string line, pending_name;
  while (std::getline(in, line)) {
    if (line.rfind("# ", 0) == 0) {
      pending_name = line.substr(2);
    } else if (line.rfind("tx:", 0) == 0) {
      all.push_back({pending_name, fromHex(line.substr(3)), {}});
    } else if (line.rfind("rx:", 0) == 0 && !all.empty()) {
      all.back().rx = fromHex(line.substr(3));
    }
  }
  return all;
}

const CapturedExchange& findExchange(const std::vector<CapturedExchange>& all,
                                     const std::string& name) {
  for (const auto& e : all) {
    if (e.name == name) return e;
  }
  throw std::runtime_error("no captured exchange named '" + name + "'");
}

}  // namespace nptest
