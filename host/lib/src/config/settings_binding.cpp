#include "neatpilot/host/config/settings_binding.hpp"

#include <charconv>
#include <system_error>

namespace host {

std::string formatSettingNumber(double v) {
  char text[32];
  // without a precision to_chars writes the shortest text that parses back to v
  const auto [end, ec] = std::to_chars(text, text + sizeof text, v);
  if (ec != std::errc()) return std::to_string(v);
  std::string out(text, end);
  // "8.54858e-06" as people write it: 8.54858e-6
  if (const auto e = out.find('e'); e != std::string::npos) {
    const auto digits = out.find_first_not_of("+-", e + 1);
    const auto nonzero = out.find_first_not_of('0', digits);
    if (nonzero != std::string::npos) out.erase(digits, nonzero - digits);
  }
  return out;
}

}  // namespace host
