// The blackbox log's encodings byte by byte, as Betaflight's readers expect them, and whole
// logs read back through the tests' own reader: every value, every predictor, I- and P-frames.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "blackbox_reader.hpp"
#include "neatpilot/hil/blackbox/blackbox_encoding.hpp"
#include "neatpilot/hil/blackbox/blackbox_log.hpp"

namespace {

using namespace hil::blackbox;

std::vector<int> bytesOf(const std::string& s) {
  std::vector<int> v;
  for (char c : s) v.push_back(static_cast<unsigned char>(c));
  return v;
}

TEST(BlackboxEncoding, VariableByteIntegersAreSevenBitsLowFirst) {
  std::string out;
  writeUnsignedVb(out, 300);
  EXPECT_EQ(bytesOf(out), (std::vector<int>{0xAC, 0x02}));
  out.clear();
  writeSignedVb(out, -1);  // zig-zag: -1 -> 1, 1 -> 2, -64 -> 127
  writeSignedVb(out, 1);
  writeSignedVb(out, -64);
  EXPECT_EQ(bytesOf(out), (std::vector<int>{0x01, 0x02, 0x7F}));
  out.clear();
  writeUnsignedVb(out, 0xFFFFFFFFu);
  EXPECT_EQ(bytesOf(out), (std::vector<int>{0xFF, 0xFF, 0xFF, 0xFF, 0x0F}));
}

TEST(BlackboxEncoding, ThreeValuesTakeTheSmallestLayoutThatHoldsAll) {
  std::string out;
  const std::int32_t small[3] = {1, -2, 0};
  writeTag2_3S32(out, std::span<const std::int32_t, 3>(small));
  EXPECT_EQ(bytesOf(out), (std::vector<int>{0x18}));  // 00 01 10 00
  out.clear();
  const std::int32_t nibbles[3] = {7, -8, 3};
  writeTag2_3S32(out, std::span<const std::int32_t, 3>(nibbles));
  EXPECT_EQ(bytesOf(out), (std::vector<int>{0x47, 0x83}));
  out.clear();
  const std::int32_t sixes[3] = {31, -32, 0};
  writeTag2_3S32(out, std::span<const std::int32_t, 3>(sixes));
  EXPECT_EQ(bytesOf(out), (std::vector<int>{0x9F, 0x20, 0x00}));
  out.clear();
  const std::int32_t wide[3] = {100, -1000, 70000};  // 1, 2 and 3 bytes
  writeTag2_3S32(out, std::span<const std::int32_t, 3>(wide));
  EXPECT_EQ(bytesOf(out),
            (std::vector<int>{0xC0 | (2 << 4) | (1 << 2), 100, 0x18, 0xFC, 0x70, 0x11, 0x01}));
}

TEST(BlackboxEncoding, FourValuesPackNibblesHighFirst) {
  std::string out;
  const std::int32_t v[4] = {0, 3, -20, 0x1234};  // zero, 4 bits, 8 bits, 16 bits
  writeTag8_4S16(out, std::span<const std::int32_t, 4>(v));
  // selector 11 10 01 00; nibbles 3 | E C | 1 2 3 4, then the last half byte padded
  EXPECT_EQ(bytesOf(out), (std::vector<int>{0xE4, 0x3E, 0xC1, 0x23, 0x40}));
  out.clear();
  const std::int32_t clamped[4] = {-2, 0, 0, 40000};  // beyond 16 bits: the largest it holds
  writeTag8_4S16(out, std::span<const std::int32_t, 4>(clamped));
  EXPECT_EQ(bytesOf(out), (std::vector<int>{0xC1, 0xE7, 0xFF, 0xF0}));
}

TEST(BlackboxEncoding, EightValuesWriteOnlyTheNonZeroAfterTheirMask) {
  std::string out;
  const std::int32_t v[3] = {0, 5, 0};
  writeTag8_8Svb(out, v);
  EXPECT_EQ(bytesOf(out), (std::vector<int>{0x02, 0x0A}));
  out.clear();
  const std::int32_t one[1] = {-3};
  writeTag8_8Svb(out, one);  // alone: no mask byte
  EXPECT_EQ(bytesOf(out), (std::vector<int>{0x05}));
}

// a log of random loops read back: every value as written, I-frames where they belong
void roundTrip(LogContents contents, int p_interval, int loops) {
  std::ostringstream bytes;
  LogHeader header;
  header.firmware_revision = "Betaflight 2025.12.0 (test) TEST";
  header.settings = {{"rollPID", "45,80,30"}};
  LogWriter writer(bytes, header, contents, p_interval, 32);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> small(-40, 40), wide(-200000, 200000), motor(48, 2047);
  std::vector<FrameValues> written;
  FrameValues v(writer.fields().size());
  for (int loop = 0; loop < loops; ++loop) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      const auto& name = writer.fields()[i].name;
      if (name.rfind("motor", 0) == 0) {
        v[i] = motor(rng);
      } else if (name == "vbatLatest") {
        v[i] = 1500 + small(rng);
      } else if (name.rfind("rcCommand", 0) == 0 || name.rfind("setpoint", 0) == 0) {
        v[i] = v[i] + small(rng) * (loop % 7 == 0 ? 300 : 1);  // steps beyond 16 bits' reach too
        v[i] = std::clamp(v[i], -30000, 30000);
      } else {
        v[i] = loop % 3 == 0 ? wide(rng) : small(rng);
      }
    }
    v[0] = loop;
    v[1] = 1000 * loop + small(rng);
    v[1] = std::max(v[1], written.empty() ? 0 : written.back()[1] + 1);
    if (loop % p_interval == 0) written.push_back(v);
    writer.writeLoop(v);
  }
  writer.finish();
  const auto log = nptest::readBlackbox(bytes.str());
  EXPECT_TRUE(log.ended);
  EXPECT_EQ(log.header.at("Firmware revision"), header.firmware_revision);
  EXPECT_EQ(log.header.at("rollPID"), "45,80,30");
  ASSERT_EQ(log.frames.size(), written.size());
  for (std::size_t f = 0; f < written.size(); ++f) {
    for (std::size_t i = 0; i < v.size(); ++i) {
      ASSERT_EQ(log.frames[f][i], written[f][i]) << writer.fields()[i].name << " frame " << f;
    }
    EXPECT_EQ(log.frame_kinds[f], written[f][0] % 32 == 0 ? 'I' : 'P') << f;
  }
}

TEST(BlackboxLog, EveryLoopComesBackWithEveryField) {
  LogContents all;
  all.pid_terms = all.setpoint = all.gyro_unfiltered = true;
  roundTrip(all, 1, 500);
}

TEST(BlackboxLog, ARateDenominatorLogsEveryNthLoop) {
  roundTrip(LogContents{}, 4, 400);
}

TEST(BlackboxLog, AnEmptyFlightIsStillALog) {
  std::ostringstream bytes;
  LogWriter writer(bytes, LogHeader{}, LogContents{}, 1, 32);
  writer.finish();
  writer.finish();  // once only
  const auto log = nptest::readBlackbox(bytes.str());
  EXPECT_TRUE(log.ended);
  EXPECT_TRUE(log.frames.empty());
  EXPECT_THROW(writer.writeLoop(FrameValues(writer.fields().size())), std::logic_error);
}

TEST(BlackboxLog, AFrameOfTheWrongSizeIsRefused) {
  std::ostringstream bytes;
  LogWriter writer(bytes, LogHeader{}, LogContents{}, 1, 32);
  EXPECT_THROW(writer.writeLoop(FrameValues(3)), std::logic_error);
}

}  // namespace
