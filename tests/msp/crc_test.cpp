#include <gtest/gtest.h>

#include <array>
#include <string_view>

#include "neatpilot/msp/framing/crc.hpp"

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

// the span form folds blocks and tails through the shifted tables; every length and start value
// must give what the definition gives byte by byte
TEST(Crc8DvbS2, SpanAgreesWithTheBitwiseDefinitionAtEveryLength) {
  std::array<std::uint8_t, 200> data{};
  std::uint32_t x = 12345;
  for (auto& d : data) {
    x = x * 1664525u + 1013904223u;
    d = static_cast<std::uint8_t>(x >> 24);
  }
  for (std::size_t n = 0; n <= data.size(); ++n) {
    for (const int start : {0, 0x5A, 0xFF}) {
      std::uint8_t expected = static_cast<std::uint8_t>(start);
      for (std::size_t i = 0; i < n; ++i) expected = msp::crc8DvbS2Bitwise(expected, data[i]);
      ASSERT_EQ(msp::crc8DvbS2(static_cast<std::uint8_t>(start),
                               std::span<const std::uint8_t>(data.data(), n)),
                expected)
          << "length " << n;
    }
  }
}

TEST(XorChecksum, FoldsBytes) {
  const std::uint8_t data[] = {0x03, 0x01, 0x00, 0x01, 0x31};
  EXPECT_EQ(msp::xorChecksum(0, data), 0x32);
}

}  // namespace
