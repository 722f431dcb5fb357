// Streaming MSP decoder: a byte-at-a-time state machine over a fixed buffer.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "neatpilot/msp/framing/frame.hpp"

namespace msp {

/// What one fed byte completed.
enum class DecodeEvent : std::uint8_t {
  None,           ///< byte consumed, no frame yet
  Frame,          ///< frame() holds a complete, checked frame
  ChecksumError,  ///< a frame ended with a wrong XOR or CRC; the parser is idle again
  Oversize,       ///< a header announced more payload than the limit; the parser is idle again
  Malformed,      ///< impossible header (jumbo request, bad v2-over-v1 envelope)
};

struct DecoderStats {
  std::uint64_t frames = 0;
  std::uint64_t checksum_errors = 0;
  std::uint64_t oversize = 0;
  std::uint64_t malformed = 0;
  std::uint64_t skipped_bytes = 0;  // bytes outside any frame (noise before '$')
};

class Decoder {
 public:
  /// `max_payload` caps what is accepted (kFcMaxRequestPayload on a device, kMaxPayload on a
  /// host); it is clamped to kMaxPayload.
  explicit Decoder(std::size_t max_payload = kMaxPayload);

  /// Feeds one byte. Never allocates, never reads past its buffer.
  DecodeEvent feed(std::uint8_t byte);

  /// Feeds bytes until one of them completes an event (stored in `event`) and returns how many
  /// were consumed; all of them, with event None, when none did. Same results as feeding byte
  /// by byte, but payload runs are copied and checksummed in bulk.
  std::size_t feed(std::span<const std::uint8_t> bytes, DecodeEvent& event);

  /// The last complete frame; valid after feed() returned Frame, until the next feed().
  const FrameView& frame() const { return frame_; }
  const DecoderStats& stats() const { return stats_; }
  std::size_t maxPayload() const { return max_payload_; }
  /// True while a frame is partly received.
  bool midFrame() const { return state_ != State::Idle; }
  /// Drops any partial frame.
  void reset() { state_ = State::Idle; }

 private:
  enum class State : std::uint8_t {
    Idle,
    Preamble,  // '$' seen
    V1Direction,
    V1Size,
    V1Cmd,
    V1JumboLenLo,
    V1JumboLenHi,
    V1Payload,
    V1Checksum,
    V2Direction,
    V2Flag,
    V2CmdLo,
    V2CmdHi,
    V2LenLo,
    V2LenHi,
    V2Payload,
    V2Crc,
  };

  DecodeEvent fail(DecodeEvent why);
  /// From Idle: when `bytes` starts with a whole, valid, plain v1 or v2 frame within the
  /// limit, takes it in one go and returns its length; else 0 and the byte path decides.
  std::size_t takeWholeFrame(std::span<const std::uint8_t> bytes);
  DecodeEvent finishV1();
  DecodeEvent finishV2();

  std::size_t max_payload_;
  State state_ = State::Idle;
  Direction direction_ = Direction::Request;
  bool jumbo_ = false;
  std::uint8_t flags_ = 0;
  std::uint16_t cmd_ = 0;
  std::size_t expected_ = 0;
  std::size_t received_ = 0;
  std::uint8_t check_ = 0;  // running XOR (v1) or CRC (v2)
  FrameView frame_{};
  DecoderStats stats_{};
  std::array<std::uint8_t, kMaxPayload + 8> buffer_{};  // v1 payload may hold a v2 envelope
};

}  // namespace msp
