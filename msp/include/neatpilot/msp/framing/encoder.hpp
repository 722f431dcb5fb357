// Frame encoder: writes one complete MSP frame into a caller-owned buffer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "neatpilot/msp/framing/frame.hpp"

namespace msp {

struct FrameHeader {
  Version version = Version::V1;
  Direction direction = Direction::Request;
  std::uint16_t cmd = 0;
  std::uint8_t flags = 0;  // v2 only
};

/// Bytes the frame will take, or nullopt when the header cannot carry the payload
/// (v1 cmd above 254, a v1 payload over 254 bytes outside the jumbo form, a jumbo request,
/// a payload over kMaxPayload).
std::optional<std::size_t> encodedSize(const FrameHeader& header, std::size_t payload_size);

/// Writes the frame into `out` and returns the bytes used, 0 if it is invalid or does not fit.
/// Never allocates.
std::size_t encodeFrameBytes(const FrameHeader& header, std::span<const std::uint8_t> payload,
                             std::span<std::uint8_t> out);

/// As encodeFrameBytes, with nullopt for a frame that is invalid or does not fit. Inline so the
/// optional is built in the caller's registers (returned from a call it round-trips the stack).
inline std::optional<std::size_t> encodeFrame(const FrameHeader& header,
                                              std::span<const std::uint8_t> payload,
                                              std::span<std::uint8_t> out) {
  const std::size_t n = encodeFrameBytes(header, payload, out);
  if (n == 0) return std::nullopt;
  return n;
}

/// The framing a reply must use for a request of the given framing (replies mirror requests;
/// a v1 reply that is too long becomes jumbo).
Version replyVersionFor(Version request_version, std::size_t reply_payload_size);

}  // namespace msp
