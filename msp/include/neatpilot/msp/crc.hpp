// Checksums of the two MSP generations.
#pragma once

#include <cstdint>
#include <span>

namespace msp {

/// One step of CRC-8/DVB-S2 (poly 0xD5, init 0, no reflection, no final xor).
constexpr std::uint8_t crc8DvbS2(std::uint8_t crc, std::uint8_t byte) {
  crc = static_cast<std::uint8_t>(crc ^ byte);
  for (int bit = 0; bit < 8; ++bit) {
    crc = (crc & 0x80) ? static_cast<std::uint8_t>((crc << 1) ^ 0xD5)
                       : static_cast<std::uint8_t>(crc << 1);
  }
  return crc;
}

constexpr std::uint8_t crc8DvbS2(std::uint8_t crc, std::span<const std::uint8_t> bytes) {
  for (std::uint8_t b : bytes) crc = crc8DvbS2(crc, b);
  return crc;
}

constexpr std::uint8_t xorChecksum(std::uint8_t acc, std::span<const std::uint8_t> bytes) {
  for (std::uint8_t b : bytes) acc = static_cast<std::uint8_t>(acc ^ b);
  return acc;
}

}  // namespace msp
