// MSP frame vocabulary shared by the encoder, the decoder and the client.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace msp {

/// How a frame is laid out on the wire.
enum class Version : std::uint8_t {
  V1,        ///< '$M', u8 size, u8 cmd, XOR checksum
  V1Jumbo,   ///< '$M' with size 0xFF and a u16 length (replies only)
  V2,        ///< '$X', u8 flag, u16 cmd, u16 size, CRC-8/DVB-S2
  V2OverV1,  ///< a v2 frame carried inside a v1 frame with cmd 255
};

/// The third byte of every frame.
enum class Direction : std::uint8_t {
  Request = '<',
  Response = '>',
  Error = '!',
};

/// v2 flag bit 0: the FC must not answer (INAV honours it, Betaflight ignores it).
inline constexpr std::uint8_t kFlagDontReply = 0x01;

/// v1 command id that announces a v2 frame inside the v1 payload.
inline constexpr std::uint8_t kV2OverV1Cmd = 255;
/// Largest v1 payload before a reply has to use the jumbo form.
inline constexpr std::size_t kV1MaxPayload = 254;
/// Betaflight drops requests whose payload exceeds its input buffer (MSP_PORT_INBUF_SIZE).
inline constexpr std::size_t kFcMaxRequestPayload = 192;
/// Largest reply payload any supported firmware sends (4096 dataflash chunk + 16 header bytes).
inline constexpr std::size_t kMaxPayload = 4112;
/// Worst-case frame overhead: v2-over-v1 jumbo = 3 + 1 + 1 + 2 + (5 inner header) + 1 + 1.
inline constexpr std::size_t kMaxFrameOverhead = 16;
inline constexpr std::size_t kMaxFrame = kMaxPayload + kMaxFrameOverhead;

/// A decoded frame. The payload points into the decoder's buffer and is valid until the next byte.
struct FrameView {
  Version version = Version::V1;
  Direction direction = Direction::Request;
  std::uint8_t flags = 0;  // v2 only
  std::uint16_t cmd = 0;
  std::span<const std::uint8_t> payload;
};

}  // namespace msp
