// Text from outside (an FC's names, a user's settings) made safe to print: a terminal would act
// on control characters and escape sequences in it.
#pragma once

#include <string>
#include <string_view>

namespace msp {

/// Control characters (below 0x20 but newline and tab, and 0x7f) and bytes from 0x80 on as
/// \xNN; everything else as it is. keep_newlines = false escapes newline and tab too.
inline std::string printable(std::string_view text, bool keep_newlines = true) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto b = static_cast<unsigned char>(c);
    const bool layout = keep_newlines && (c == '\n' || c == '\t');
    if ((b < 0x20 && !layout) || b >= 0x7f) {
      out += "\\x";
      out += kHex[b >> 4];
      out += kHex[b & 15];
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace msp
