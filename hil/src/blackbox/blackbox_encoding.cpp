#include "neatpilot/hil/blackbox/blackbox_encoding.hpp"

#include <algorithm>

namespace hil::blackbox {
namespace {

std::uint32_t zigzag(std::int32_t v) {
  return (static_cast<std::uint32_t>(v) << 1) ^ static_cast<std::uint32_t>(v >> 31);
}

bool fitsSigned(std::int32_t v, int bits) {
  const std::int32_t limit = std::int32_t{1} << (bits - 1);
  return v >= -limit && v < limit;
}

std::uint8_t low(std::int32_t v, int bits) {
  return static_cast<std::uint8_t>(static_cast<std::uint32_t>(v) & ((1u << bits) - 1u));
}

void put(std::string& out, std::uint32_t byte) {
  out.push_back(static_cast<char>(byte & 0xFF));
}

// the selector's byte count for one value of a 8..32-bit group: 0 = 1 byte ... 3 = 4 bytes
int byteClass(std::int32_t v) {
  if (fitsSigned(v, 8)) return 0;
  if (fitsSigned(v, 16)) return 1;
  if (fitsSigned(v, 24)) return 2;
  return 3;
}

}  // namespace

void writeUnsignedVb(std::string& out, std::uint32_t value) {
  while (value > 0x7F) {
    put(out, (value & 0x7F) | 0x80);
    value >>= 7;
  }
  put(out, value);
}

void writeSignedVb(std::string& out, std::int32_t value) {
  writeUnsignedVb(out, zigzag(value));
}

void writeNeg14Bit(std::string& out, std::int32_t value) {
  writeUnsignedVb(out, static_cast<std::uint32_t>(-value) & 0x3FFF);
}

void writeTag8_8Svb(std::string& out, std::span<const std::int32_t> values) {
  if (values.size() == 1) {
    writeSignedVb(out, values[0]);
    return;
  }
  std::uint32_t header = 0;
  for (std::size_t i = 0; i < values.size() && i < 8; ++i) {
    if (values[i] != 0) header |= 1u << i;
  }
  put(out, header);
  for (std::size_t i = 0; i < values.size() && i < 8; ++i) {
    if (values[i] != 0) writeSignedVb(out, values[i]);
  }
}

void writeTag2_3S32(std::string& out, std::span<const std::int32_t, 3> v) {
  const auto all_fit = [&](int bits) {
    return std::all_of(v.begin(), v.end(), [bits](std::int32_t x) { return fitsSigned(x, bits); });
  };
  if (all_fit(2)) {
    put(out, (low(v[0], 2) << 4) | (low(v[1], 2) << 2) | low(v[2], 2));
  } else if (all_fit(4)) {
    put(out, 0x40u | low(v[0], 4));
    put(out, (low(v[1], 4) << 4) | low(v[2], 4));
  } else if (all_fit(6)) {
    put(out, 0x80u | low(v[0], 6));
    put(out, low(v[1], 6));
    put(out, low(v[2], 6));
  } else {
    std::uint32_t selector = 0xC0;
    for (int i = 0; i < 3; ++i) selector |= static_cast<std::uint32_t>(byteClass(v[i])) << (2 * i);
    put(out, selector);
    for (int i = 0; i < 3; ++i) {
      const auto u = static_cast<std::uint32_t>(v[i]);
      for (int b = 0; b <= byteClass(v[i]); ++b) put(out, u >> (8 * b));
    }
  }
}

void writeTag8_4S16(std::string& out, std::span<const std::int32_t, 4> values) {
  std::int32_t v[4];
  std::uint32_t selector = 0;
  for (int i = 0; i < 4; ++i) {
    v[i] = std::clamp<std::int32_t>(values[i], -32768, 32767);
    const std::uint32_t kind = v[i] == 0             ? 0
                               : fitsSigned(v[i], 4) ? 1
                               : fitsSigned(v[i], 8) ? 2
                                                     : 3;
    selector |= kind << (2 * i);
  }
  put(out, selector);
  // nibbles go high first; a byte is written once both halves are known
  std::uint32_t pending = 0;
  bool half = false;
  const auto nibble = [&](std::uint32_t n) {
    if (half) {
      put(out, pending | (n & 0x0F));
      half = false;
    } else {
      pending = (n & 0x0F) << 4;
      half = true;
    }
  };
  for (int i = 0; i < 4; ++i) {
    const auto u = static_cast<std::uint32_t>(v[i]);
    switch ((selector >> (2 * i)) & 3) {
      case 1:
        nibble(u);
        break;
      case 2:
        nibble(u >> 4);
        nibble(u);
        break;
      case 3:
        nibble(u >> 12);
        nibble(u >> 8);
        nibble(u >> 4);
        nibble(u);
        break;
      default:
        break;
    }
  }
  if (half) put(out, pending);
}

}  // namespace hil::blackbox
