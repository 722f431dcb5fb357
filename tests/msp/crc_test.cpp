#include <gtest/gtest.h>

#include <string_view>

#include "neatpilot/msp/crc.hpp"

namespace {

std::span<const std::uint8_t> bytesOf(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

TEST(Crc8DvbS2, StandardCheckValue) {
  // the catalogued check value of CRC-8/DVB-S2 over "123456789"
  EXPECT_EQ(msp::crc8DvbS2(0, bytesOf("123456789")), 0xBC);
}

TEST(Crc8DvbS2, IsComputableAtCompileTime) {
  constexpr std::uint8_t c = msp::crc8DvbS2(0, std::uint8_t{0x01});
  static_assert(c == 0xD5);
  EXPECT_EQ(c, 0xD5);
}

TEST(Crc8DvbS2, TableAgreesWithTheBitwiseDefinition) {
  for (int crc = 0; crc < 256; ++crc) {
    for (int b = 0; b < 256; ++b) {
      ASSERT_EQ(
          msp::crc8DvbS2(static_cast<std::uint8_t>(crc), static_cast<std::uint8_t>(b)),
          msp::crc8DvbS2Bitwise(static_cast<std::uint8_t>(crc), static_cast<std::uint8_t>(b)));
    }
  }
}

TEST(XorChecksum, FoldsBytes) {
  const std::uint8_t data[] = {0x03, 0x01, 0x00, 0x01, 0x31};
  EXPECT_EQ(msp::xorChecksum(0, data), 0x32);
}

}  // namespace
