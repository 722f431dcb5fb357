// Checksums of the two MSP generations.
#pragma once

#include <array>
#include <cstdint>
#include <span>

namespace msp {

/// CRC-8/DVB-S2 (poly 0xD5, init 0, no reflection, no final xor), bit by bit: the definition.
constexpr std::uint8_t crc8DvbS2Bitwise(std::uint8_t crc, std::uint8_t byte) {
  crc = static_cast<std::uint8_t>(crc ^ byte);
  for (int bit = 0; bit < 8; ++bit) {
    crc = (crc & 0x80) ? static_cast<std::uint8_t>((crc << 1) ^ 0xD5)
                       : static_cast<std::uint8_t>(crc << 1);
  }
  return crc;
}

namespace detail {
// kCrc8Tables[k][x]: the CRC of byte x followed by k zero bytes. CRC is linear, so eight bytes
// fold into eight independent lookups (slicing-by-8) instead of a chain of eight.
constexpr std::array<std::array<std::uint8_t, 256>, 8> makeCrc8Tables() {
  std::array<std::array<std::uint8_t, 256>, 8> t{};
  for (int i = 0; i < 256; ++i)
    t[0][static_cast<std::size_t>(i)] = crc8DvbS2Bitwise(0, static_cast<std::uint8_t>(i));
  for (std::size_t k = 1; k < 8; ++k) {
    for (std::size_t i = 0; i < 256; ++i) t[k][i] = t[0][t[k - 1][i]];
  }
  return t;
}
inline constexpr auto kCrc8Tables = makeCrc8Tables();
inline constexpr const std::array<std::uint8_t, 256>& kCrc8Table = kCrc8Tables[0];
}  // namespace detail

/// One step of CRC-8/DVB-S2 by table lookup (the hot path: one lookup per byte).
constexpr std::uint8_t crc8DvbS2(std::uint8_t crc, std::uint8_t byte) {
  return detail::kCrc8Table[static_cast<std::uint8_t>(crc ^ byte)];
}

constexpr std::uint8_t crc8DvbS2(std::uint8_t crc, std::span<const std::uint8_t> bytes) {
  const auto& t = detail::kCrc8Tables;
  std::size_t i = 0;
  for (; i + 8 <= bytes.size(); i += 8) {
    crc = static_cast<std::uint8_t>(t[7][crc ^ bytes[i]] ^ t[6][bytes[i + 1]] ^ t[5][bytes[i + 2]] ^
                                    t[4][bytes[i + 3]] ^ t[3][bytes[i + 4]] ^ t[2][bytes[i + 5]] ^
                                    t[1][bytes[i + 6]] ^ t[0][bytes[i + 7]]);
  }
  for (; i < bytes.size(); ++i) crc = crc8DvbS2(crc, bytes[i]);
  return crc;
}

constexpr std::uint8_t xorChecksum(std::uint8_t acc, std::span<const std::uint8_t> bytes) {
  for (std::uint8_t b : bytes) acc = static_cast<std::uint8_t>(acc ^ b);
  return acc;
}

}  // namespace msp
