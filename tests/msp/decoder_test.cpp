#include <gtest/gtest.h>

#include <array>
#include <optional>
#include <random>
#include <vector>

#include "capture.hpp"
#include "neatpilot/msp/framing/decoder.hpp"
#include "neatpilot/msp/framing/encoder.hpp"
#include "neatpilot/msp/ids.hpp"

namespace {

using nptest::fromHex;

struct Decoded {
  msp::Version version;
  msp::Direction direction;
  std::uint8_t flags;
  std::uint16_t cmd;
  std::vector<std::uint8_t> payload;
};

struct FeedResult {
  std::vector<Decoded> frames;
  std::vector<msp::DecodeEvent> errors;
};

FeedResult feedAll(msp::Decoder& d, const std::vector<std::uint8_t>& bytes) {
  FeedResult r;
  for (auto b : bytes) {
    const auto e = d.feed(b);
    if (e == msp::DecodeEvent::Frame) {
      const auto& f = d.frame();
      r.frames.push_back(
          {f.version, f.direction, f.flags, f.cmd, {f.payload.begin(), f.payload.end()}});
    } else if (e != msp::DecodeEvent::None) {
      r.errors.push_back(e);
    }
  }
  return r;
}

// the one frame a fresh decoder finds in `bytes`, or none when it finds another count or an error
std::optional<Decoded> soleFrame(const std::vector<std::uint8_t>& bytes) {
  msp::Decoder d;
  auto r = feedAll(d, bytes);
  if (r.frames.size() != 1 || !r.errors.empty()) return std::nullopt;
  return r.frames.front();
}

std::vector<std::uint8_t> frameBytes(msp::FrameHeader h, const std::vector<std::uint8_t>& payload) {
  std::array<std::uint8_t, msp::kMaxFrame> buf{};
  const auto n = msp::encodeFrame(h, payload, buf);
  return {buf.begin(), buf.begin() + static_cast<long>(n.value())};
}

TEST(Decoder, V1Reply) {
  const auto f = soleFrame(fromHex("244D3E030100013132"));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->version, msp::Version::V1);
  EXPECT_EQ(f->direction, msp::Direction::Response);
  EXPECT_EQ(f->cmd, msp::id::kApiVersion);
  EXPECT_EQ(f->payload, (std::vector<std::uint8_t>{0x00, 0x01, 0x31}));
}

TEST(Decoder, V2SimulatorRequest) {
  const auto f = soleFrame(fromHex("24583C001F200200020 17A"));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->version, msp::Version::V2);
  EXPECT_EQ(f->cmd, msp::id::kInavSimulator);
  EXPECT_EQ(f->payload, (std::vector<std::uint8_t>{0x02, 0x01}));
}

TEST(Decoder, V2OverV1UnwrapsInnerFrame) {
  const auto f = soleFrame(fromHex("244D3C06FF000100000045BD"));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->version, msp::Version::V2OverV1);
  EXPECT_EQ(f->cmd, msp::id::kApiVersion);
  EXPECT_TRUE(f->payload.empty());
}

TEST(Decoder, V2OverV1WithBadInnerCrcIsAChecksumError) {
  msp::Decoder d;
  auto bytes = fromHex("244D3C06FF000100000045BD");
  bytes[10] ^= 0x01;  // inner CRC
  bytes[11] ^= 0x01;  // keep the outer XOR valid
  const auto r = feedAll(d, bytes);
  EXPECT_TRUE(r.frames.empty());
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0], msp::DecodeEvent::ChecksumError);
}

TEST(Decoder, JumboReply) {
  std::vector<std::uint8_t> payload(287);
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<std::uint8_t>(i);
  const auto f =
      soleFrame(frameBytes({msp::Version::V1Jumbo, msp::Direction::Response, 116, 0}, payload));
  ASSERT_TRUE(f);
  EXPECT_EQ(f->version, msp::Version::V1Jumbo);
  EXPECT_EQ(f->payload, payload);
}

TEST(Decoder, ErrorRepliesOfBothVersions) {
  msp::Decoder d;
  const auto r = feedAll(d, fromHex("244D2100E6E6 24582100FF3F00000C"));
  ASSERT_EQ(r.frames.size(), 2u);
  EXPECT_EQ(r.frames[0].direction, msp::Direction::Error);
  EXPECT_EQ(r.frames[0].cmd, 230);
  EXPECT_EQ(r.frames[1].direction, msp::Direction::Error);
  EXPECT_EQ(r.frames[1].version, msp::Version::V2);
  EXPECT_EQ(r.frames[1].cmd, 0x3FFF);
}

TEST(Decoder, SplitInputAtEveryBoundary) {
  const auto frame = frameBytes({msp::Version::V2, msp::Direction::Response, 0x201F, 0},
                                std::vector<std::uint8_t>(58, 0x5A));
  for (std::size_t cut = 0; cut <= frame.size(); ++cut) {
    msp::Decoder d;
    auto a = feedAll(d, {frame.begin(), frame.begin() + static_cast<long>(cut)});
    auto b = feedAll(d, {frame.begin() + static_cast<long>(cut), frame.end()});
    EXPECT_EQ(a.frames.size() + b.frames.size(), 1u) << "cut at " << cut;
    EXPECT_EQ(d.stats().frames, 1u);
  }
}

TEST(Decoder, ConcatenatedFramesOfMixedVersions) {
  std::vector<std::uint8_t> stream;
  for (int i = 0; i < 10; ++i) {
    const auto v = (i % 3 == 0)   ? msp::Version::V1
                   : (i % 3 == 1) ? msp::Version::V2
                                  : msp::Version::V2OverV1;
    const auto f = frameBytes(
        {v, msp::Direction::Response, static_cast<std::uint16_t>(100 + i), 0},
        std::vector<std::uint8_t>(static_cast<std::size_t>(i), static_cast<std::uint8_t>(i)));
    stream.insert(stream.end(), f.begin(), f.end());
  }
  msp::Decoder d;
  const auto r = feedAll(d, stream);
  ASSERT_EQ(r.frames.size(), 10u);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(r.frames[static_cast<std::size_t>(i)].cmd, 100 + i);
    EXPECT_EQ(r.frames[static_cast<std::size_t>(i)].payload.size(), static_cast<std::size_t>(i));
  }
  EXPECT_TRUE(r.errors.empty());
}

TEST(Decoder, CorruptedByteIsCountedAndTheNextFrameStillDecodes) {
  const auto good = fromHex("244D3E030100013132");
  for (std::size_t i = 3; i < good.size(); ++i) {
    auto bad = good;
    bad[i] ^= 0x10;
    std::vector<std::uint8_t> stream = bad;
    // a length byte may now announce more payload: pad with noise that holds no '$'
    stream.insert(stream.end(), 40, 0x00);
    stream.insert(stream.end(), good.begin(), good.end());
    msp::Decoder d;
    const auto r = feedAll(d, stream);
    ASSERT_FALSE(r.frames.empty()) << "byte " << i;
    EXPECT_EQ(r.frames.back().payload, (std::vector<std::uint8_t>{0x00, 0x01, 0x31}))
        << "byte " << i;
    EXPECT_EQ(d.stats().checksum_errors + d.stats().oversize, 1u) << "byte " << i;
  }
}

TEST(Decoder, TruncatedFrameThenFreshFrame) {
  const auto good = fromHex("24583E0001000300000131B3");
  msp::Decoder d;
  auto r = feedAll(d, {good.begin(), good.begin() + 7});
  EXPECT_TRUE(r.frames.empty());
  EXPECT_TRUE(d.midFrame());
  d.reset();  // what a client does after a timeout
  r = feedAll(d, good);
  ASSERT_EQ(r.frames.size(), 1u);
  EXPECT_EQ(r.frames[0].payload, (std::vector<std::uint8_t>{0x00, 0x01, 0x31}));
}

TEST(Decoder, ResyncsAfterGarbage) {
  msp::Decoder d;
  auto stream = fromHex("0055AA 24 24 244D 78 24 4D3C000202");
  const auto r = feedAll(d, stream);
  ASSERT_EQ(r.frames.size(), 1u);
  EXPECT_EQ(r.frames[0].cmd, msp::id::kFcVariant);
  EXPECT_GT(d.stats().skipped_bytes, 3u);
}

TEST(Decoder, OversizeRequestIsDroppedOnADevice) {
  // a device accepts requests up to 192 bytes, as Betaflight's input buffer does
  msp::Decoder d(msp::kFcMaxRequestPayload);
  auto big = frameBytes({msp::Version::V2, msp::Direction::Request, 200, 0},
                        std::vector<std::uint8_t>(193, 0x11));
  auto r = feedAll(d, big);
  EXPECT_TRUE(r.frames.empty());
  ASSERT_FALSE(r.errors.empty());
  EXPECT_EQ(r.errors[0], msp::DecodeEvent::Oversize);
  EXPECT_EQ(d.stats().oversize, 1u);
  auto ok = frameBytes({msp::Version::V2, msp::Direction::Request, 200, 0},
                       std::vector<std::uint8_t>(192, 0x11));
  r = feedAll(d, ok);
  EXPECT_EQ(r.frames.size(), 1u);
}

TEST(Decoder, JumboRequestIsMalformed) {
  msp::Decoder d;
  const auto r = feedAll(d, fromHex("244D3CFF74 0100 00 74"));
  EXPECT_TRUE(r.frames.empty());
  ASSERT_FALSE(r.errors.empty());
  EXPECT_EQ(r.errors[0], msp::DecodeEvent::Malformed);
}

TEST(Decoder, V2OverV1WithInconsistentLengthIsMalformed) {
  // outer v1 size 6 but the inner header announces 4 payload bytes
  std::vector<std::uint8_t> inner = {0x00, 0x01, 0x00, 0x04, 0x00, 0x00};
  std::vector<std::uint8_t> frame = {'$', 'M', '<', 6, 0xFF};
  frame.insert(frame.end(), inner.begin(), inner.end());
  std::uint8_t x = 6 ^ 0xFF;
  for (auto b : inner) x ^= b;
  frame.push_back(x);
  msp::Decoder d;
  const auto r = feedAll(d, frame);
  EXPECT_TRUE(r.frames.empty());
  EXPECT_EQ(d.stats().malformed, 1u);
}

// the bulk path must see exactly what byte-by-byte feeding sees, whatever the chunking
TEST(Decoder, BulkFeedMatchesBytewiseFeed) {
  std::mt19937 rng(99);
  std::vector<std::uint8_t> stream;
  for (int i = 0; i < 300; ++i) {
    const auto v = static_cast<msp::Version>(rng() % 4);
    const auto dir =
        v == msp::Version::V1Jumbo ? msp::Direction::Response : msp::Direction::Request;
    std::vector<std::uint8_t> payload(rng() % 300);
    for (auto& b : payload) b = static_cast<std::uint8_t>(rng());
    std::array<std::uint8_t, msp::kMaxFrame> buf{};
    const auto cmd = static_cast<std::uint16_t>(
        v == msp::Version::V1 || v == msp::Version::V1Jumbo ? rng() % 255 : rng());
    if (const auto n = msp::encodeFrame({v, dir, cmd, 0}, payload, buf)) {
      stream.insert(stream.end(), buf.begin(), buf.begin() + static_cast<long>(*n));
    }
    if (rng() % 4 == 0) stream.push_back(static_cast<std::uint8_t>(rng()));        // noise
    if (rng() % 8 == 0 && !stream.empty()) stream[rng() % stream.size()] ^= 0x40;  // corruption
  }
  msp::Decoder bytewise(1000);
  std::vector<std::pair<msp::DecodeEvent, std::vector<std::uint8_t>>> expected;
  for (auto b : stream) {
    const auto e = bytewise.feed(b);
    if (e != msp::DecodeEvent::None) {
      expected.emplace_back(e, e == msp::DecodeEvent::Frame
                                   ? std::vector<std::uint8_t>(bytewise.frame().payload.begin(),
                                                               bytewise.frame().payload.end())
                                   : std::vector<std::uint8_t>{});
    }
  }
  ASSERT_GT(expected.size(), 100u);
  for (std::size_t chunk : {1u, 7u, 64u, 100000u}) {
    msp::Decoder bulk(1000);
    std::vector<std::pair<msp::DecodeEvent, std::vector<std::uint8_t>>> got;
    for (std::size_t start = 0; start < stream.size(); start += chunk) {
      std::span<const std::uint8_t> part(stream.data() + start,
                                         std::min(chunk, stream.size() - start));
      while (!part.empty()) {
        msp::DecodeEvent e;
        const auto used = bulk.feed(part, e);
        part = part.subspan(used);
        if (e != msp::DecodeEvent::None) {
          got.emplace_back(e, e == msp::DecodeEvent::Frame
                                  ? std::vector<std::uint8_t>(bulk.frame().payload.begin(),
                                                              bulk.frame().payload.end())
                                  : std::vector<std::uint8_t>{});
        }
      }
    }
    EXPECT_EQ(got, expected) << "chunk " << chunk;
    EXPECT_EQ(bulk.stats().skipped_bytes, bytewise.stats().skipped_bytes);
  }
}

TEST(Decoder, RandomNoiseNeverYieldsBadFramesAndKeepsWorking) {
  std::mt19937 rng(1234);
  std::uniform_int_distribution<int> byte(0, 255);
  msp::Decoder d;
  std::vector<std::uint8_t> noise(200000);
  for (auto& b : noise) b = static_cast<std::uint8_t>(byte(rng));
  for (auto b : noise) {
    if (d.feed(b) == msp::DecodeEvent::Frame) {
      EXPECT_LE(d.frame().payload.size(), msp::kMaxPayload);
    }
  }
  d.reset();
  const auto r = feedAll(d, fromHex("244D3E030100013132"));
  EXPECT_EQ(r.frames.size(), 1u);
}

}  // namespace
