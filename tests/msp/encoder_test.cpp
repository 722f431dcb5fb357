#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "capture.hpp"
#include "neatpilot/msp/framing/encoder.hpp"
#include "neatpilot/msp/ids.hpp"

namespace {

using nptest::fromHex;

std::vector<std::uint8_t> encode(msp::FrameHeader h, std::vector<std::uint8_t> payload) {
  std::array<std::uint8_t, msp::kMaxFrame> buf{};
  const auto n = msp::encodeFrame(h, payload, buf);
  EXPECT_TRUE(n.has_value());
  if (!n) return {};
  return {buf.begin(), buf.begin() + static_cast<long>(*n)};
}

constexpr auto kReq = msp::Direction::Request;
constexpr auto kRep = msp::Direction::Response;

// golden frames of reference/protocol.md section 1
TEST(Encoder, V1ApiVersionRequest) {
  EXPECT_EQ(encode({msp::Version::V1, kReq, msp::id::kApiVersion, 0}, {}), fromHex("244D3C000101"));
}

TEST(Encoder, V1ApiVersionReply) {
  EXPECT_EQ(encode({msp::Version::V1, kRep, msp::id::kApiVersion, 0}, {0x00, 0x01, 0x31}),
            fromHex("244D3E030100013132"));
}

TEST(Encoder, V1EmptyRequests) {
  EXPECT_EQ(encode({msp::Version::V1, kReq, msp::id::kStatus, 0}, {}), fromHex("244D3C006565"));
  EXPECT_EQ(encode({msp::Version::V1, kReq, msp::id::kMotor, 0}, {}), fromHex("244D3C006868"));
  EXPECT_EQ(encode({msp::Version::V1, kReq, msp::id::kRc, 0}, {}), fromHex("244D3C006969"));
  EXPECT_EQ(encode({msp::Version::V1, kReq, msp::id::kAttitude, 0}, {}), fromHex("244D3C006C6C"));
}

TEST(Encoder, V2ApiVersionRequest) {
  EXPECT_EQ(encode({msp::Version::V2, kReq, msp::id::kApiVersion, 0}, {}),
            fromHex("24583C000100000045"));
}

TEST(Encoder, V2SimulatorToggleRequests) {
  EXPECT_EQ(encode({msp::Version::V2, kReq, msp::id::kInavSimulator, 0}, {0x02, 0x01}),
            fromHex("24583C001F2002000201 7A"));
  EXPECT_EQ(encode({msp::Version::V2, kReq, msp::id::kInavSimulator, 0}, {0x02, 0x00}),
            fromHex("24583C001F2002000200AF"));
}

TEST(Encoder, V2OverV1ApiVersion) {
  EXPECT_EQ(encode({msp::Version::V2OverV1, kReq, msp::id::kApiVersion, 0}, {}),
            fromHex("244D3C06FF000100000045BD"));
}

TEST(Encoder, V1JumboReplyCarriesU16Length) {
  std::vector<std::uint8_t> payload(300, 0x41);
  const auto frame = encode({msp::Version::V1Jumbo, kRep, msp::id::kBoxNames, 0}, payload);
  ASSERT_EQ(frame.size(), 300u + 8u);
  EXPECT_EQ(frame[3], 0xFF);
  EXPECT_EQ(frame[4], msp::id::kBoxNames);
  EXPECT_EQ(frame[5] | (frame[6] << 8), 300);
}

TEST(Encoder, RefusesWhatTheWireCannotCarry) {
  std::array<std::uint8_t, msp::kMaxFrame> buf{};
  std::vector<std::uint8_t> big(255, 0);
  // v1 has no room for cmd ids above 254 or payloads above 254 bytes
  EXPECT_FALSE(msp::encodeFrame({msp::Version::V1, kReq, 0x201F, 0}, {}, buf));
  EXPECT_FALSE(msp::encodeFrame({msp::Version::V1, kRep, 1, 0}, big, buf));
  // jumbo frames are replies only
  EXPECT_FALSE(msp::encodeFrame({msp::Version::V1Jumbo, kReq, 1, 0}, big, buf));
  // too small an output buffer
  std::array<std::uint8_t, 5> tiny{};
  EXPECT_FALSE(msp::encodeFrame({msp::Version::V1, kReq, 1, 0}, {}, tiny));
  std::vector<std::uint8_t> huge(msp::kMaxPayload + 1, 0);
  EXPECT_FALSE(msp::encodeFrame({msp::Version::V2, kRep, 1, 0}, huge, buf));
}

TEST(Encoder, ReplyFramingMirrorsRequest) {
  EXPECT_EQ(msp::replyVersionFor(msp::Version::V1, 10), msp::Version::V1);
  EXPECT_EQ(msp::replyVersionFor(msp::Version::V1, 287), msp::Version::V1Jumbo);
  EXPECT_EQ(msp::replyVersionFor(msp::Version::V2, 287), msp::Version::V2);
  EXPECT_EQ(msp::replyVersionFor(msp::Version::V2OverV1, 3), msp::Version::V2OverV1);
}

}  // namespace
