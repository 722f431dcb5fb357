#include "neatpilot/msp/encoder.hpp"

#include <cstring>

#include "neatpilot/msp/crc.hpp"

namespace msp {
namespace {

constexpr std::size_t kV1Overhead = 6;       // '$' 'M' dir size cmd chk
constexpr std::size_t kJumboOverhead = 8;    // + u16 length
constexpr std::size_t kV2Overhead = 9;       // '$' 'X' dir flag cmd16 len16 crc
constexpr std::size_t kV2EnvelopeExtra = 6;  // flag cmd16 len16 crc inside a v1 payload

std::uint8_t lo(std::size_t v) {
  return static_cast<std::uint8_t>(v & 0xFF);
}
std::uint8_t hi(std::size_t v) {
  return static_cast<std::uint8_t>((v >> 8) & 0xFF);
}

}  // namespace

std::optional<std::size_t> encodedSize(const FrameHeader& header, std::size_t payload_size) {
  if (payload_size > kMaxPayload) return std::nullopt;
  const bool is_request = header.direction == Direction::Request;
  switch (header.version) {
    case Version::V1:
      if (header.cmd >= kV2OverV1Cmd || payload_size > kV1MaxPayload) return std::nullopt;
      return kV1Overhead + payload_size;
    case Version::V1Jumbo:
      if (header.cmd >= kV2OverV1Cmd || is_request) return std::nullopt;
      return kJumboOverhead + payload_size;
    case Version::V2:
      return kV2Overhead + payload_size;
    case Version::V2OverV1: {
      const std::size_t inner = payload_size + kV2EnvelopeExtra;
      if (inner <= kV1MaxPayload) return kV1Overhead + inner;
      if (is_request) return std::nullopt;
      return kJumboOverhead + inner;
    }
  }
  return std::nullopt;
}

std::optional<std::size_t> encodeFrame(const FrameHeader& header,
                                       std::span<const std::uint8_t> payload,
                                       std::span<std::uint8_t> out) {
  const auto size = encodedSize(header, payload.size());
  if (!size || *size > out.size()) return std::nullopt;
  const std::size_t n = payload.size();
  std::uint8_t* p = out.data();
  *p++ = '$';
  if (header.version == Version::V2) {
    *p++ = 'X';
    *p++ = static_cast<std::uint8_t>(header.direction);
    std::uint8_t* crc_start = p;
    *p++ = header.flags;
    *p++ = lo(header.cmd);
    *p++ = hi(header.cmd);
    *p++ = lo(n);
    *p++ = hi(n);
    if (n) std::memcpy(p, payload.data(), n);
    p += n;
    *p = crc8DvbS2(
        0, std::span<const std::uint8_t>(crc_start, static_cast<std::size_t>(p - crc_start)));
    return *size;
  }

  *p++ = 'M';
  *p++ = static_cast<std::uint8_t>(header.direction);
  const bool envelope = header.version == Version::V2OverV1;
  const std::size_t v1_len = envelope ? n + kV2EnvelopeExtra : n;
  const bool jumbo = v1_len > kV1MaxPayload || header.version == Version::V1Jumbo;
  std::uint8_t* xor_start = p;
  if (jumbo) {
    *p++ = 0xFF;
    *p++ = envelope ? kV2OverV1Cmd : lo(header.cmd);
    *p++ = lo(v1_len);
    *p++ = hi(v1_len);
  } else {
    *p++ = lo(v1_len);
    *p++ = envelope ? kV2OverV1Cmd : lo(header.cmd);
  }
  if (envelope) {
    std::uint8_t* crc_start = p;
    *p++ = header.flags;
    *p++ = lo(header.cmd);
    *p++ = hi(header.cmd);
    *p++ = lo(n);
    *p++ = hi(n);
    if (n) std::memcpy(p, payload.data(), n);
    p += n;
    const auto inner =
        std::span<const std::uint8_t>(crc_start, static_cast<std::size_t>(p - crc_start));
    *p = crc8DvbS2(0, inner);
    ++p;
  } else {
    if (n) std::memcpy(p, payload.data(), n);
    p += n;
  }
  *p = xorChecksum(
      0, std::span<const std::uint8_t>(xor_start, static_cast<std::size_t>(p - xor_start)));
  return *size;
}

Version replyVersionFor(Version request_version, std::size_t reply_payload_size) {
  if (request_version == Version::V1 && reply_payload_size > kV1MaxPayload) return Version::V1Jumbo;
  if (request_version == Version::V1Jumbo) return Version::V1Jumbo;
  return request_version;
}

}  // namespace msp
