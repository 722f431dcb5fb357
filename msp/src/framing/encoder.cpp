#include "neatpilot/msp/framing/encoder.hpp"

#include <array>
#include <cstring>

#include "neatpilot/msp/framing/crc.hpp"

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

// The checksums run over the header values and the caller's payload, not over the bytes just
// written to `out`: reading a frame back right after writing it stalls on store forwarding.
std::size_t encodeFrameBytes(const FrameHeader& header, std::span<const std::uint8_t> payload,
                             std::span<std::uint8_t> out) {
  const auto size = encodedSize(header, payload.size());
  if (!size || *size > out.size()) return 0;
  const std::size_t n = payload.size();
  std::uint8_t* p = out.data();
  *p++ = '$';
  if (header.version == Version::V2) {
    *p++ = 'X';
    *p++ = static_cast<std::uint8_t>(header.direction);
    const std::array<std::uint8_t, 5> head{header.flags, lo(header.cmd), hi(header.cmd), lo(n),
                                           hi(n)};
    std::memcpy(p, head.data(), head.size());
    p += head.size();
    if (n) std::memcpy(p, payload.data(), n);
    p += n;
    *p = crc8DvbS2(crc8DvbS2(0, head), payload);
    return *size;
  }

  *p++ = 'M';
  *p++ = static_cast<std::uint8_t>(header.direction);
  const bool envelope = header.version == Version::V2OverV1;
  const std::size_t v1_len = envelope ? n + kV2EnvelopeExtra : n;
  const bool jumbo = v1_len > kV1MaxPayload || header.version == Version::V1Jumbo;
  const std::uint8_t v1_cmd = envelope ? kV2OverV1Cmd : lo(header.cmd);
  std::uint8_t check = 0;
  if (jumbo) {
    const std::array<std::uint8_t, 4> head{0xFF, v1_cmd, lo(v1_len), hi(v1_len)};
    std::memcpy(p, head.data(), head.size());
    p += head.size();
    check = xorChecksum(0, head);
  } else {
    const std::array<std::uint8_t, 2> head{lo(v1_len), v1_cmd};
    std::memcpy(p, head.data(), head.size());
    p += head.size();
    check = xorChecksum(0, head);
  }
  if (envelope) {
    const std::array<std::uint8_t, 5> inner{header.flags, lo(header.cmd), hi(header.cmd), lo(n),
                                            hi(n)};
    std::memcpy(p, inner.data(), inner.size());
    p += inner.size();
    if (n) std::memcpy(p, payload.data(), n);
    p += n;
    const std::uint8_t crc = crc8DvbS2(crc8DvbS2(0, inner), payload);
    *p++ = crc;
    check = static_cast<std::uint8_t>(check ^ xorChecksum(0, inner) ^ crc);
  } else {
    if (n) std::memcpy(p, payload.data(), n);
    p += n;
  }
  *p = static_cast<std::uint8_t>(check ^ xorChecksum(0, payload));
  return *size;
}

Version replyVersionFor(Version request_version, std::size_t reply_payload_size) {
  if (request_version == Version::V1 && reply_payload_size > kV1MaxPayload) return Version::V1Jumbo;
  if (request_version == Version::V1Jumbo) return Version::V1Jumbo;
  return request_version;
}

}  // namespace msp
