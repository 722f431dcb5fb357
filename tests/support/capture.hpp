// Reads the Betaflight SITL request/response capture (tests/testdata).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace nptest {

struct CapturedExchange {
  std::string name;
  std::vector<std::uint8_t> tx;
  std::vector<std::uint8_t> rx;
};

std::vector<std::uint8_t> fromHex(const std::string& hex);
std::vector<CapturedExchange> loadBetaflightCapture();
const CapturedExchange& findExchange(const std::vector<CapturedExchange>& all,
                                     const std::string& name);

}  // namespace nptest
