#include "neatpilot/msp/framing/decoder.hpp"

#include <algorithm>
#include <cstring>

#include "neatpilot/msp/framing/crc.hpp"

namespace msp {
namespace {

constexpr std::size_t kEnvelopeExtra = 6;  // flag, cmd16, len16, crc

bool isDirection(std::uint8_t b) {
  return b == '<' || b == '>' || b == '!';
}

// A frame's payload in 16-byte pieces: GCC expands a bounded memcpy of unknown length into
// `rep movsq`, whose start-up costs more than copying a whole 60-byte payload.
void copyPayload(std::uint8_t* dst, const std::uint8_t* src, std::size_t n) {
  if (n >= 16) {
    std::size_t i = 0;
    for (; i + 16 <= n; i += 16) std::memcpy(dst + i, src + i, 16);
    if (i < n) std::memcpy(dst + n - 16, src + n - 16, 16);
  } else if (n >= 8) {
    std::memcpy(dst, src, 8);
    std::memcpy(dst + n - 8, src + n - 8, 8);
  } else {
    for (std::size_t i = 0; i < n; ++i) dst[i] = src[i];
  }
}

}  // namespace

Decoder::Decoder(std::size_t max_payload) : max_payload_(std::min(max_payload, kMaxPayload)) {}

DecodeEvent Decoder::fail(DecodeEvent why) {
  state_ = State::Idle;
  switch (why) {
    case DecodeEvent::ChecksumError:
      ++stats_.checksum_errors;
      break;
    case DecodeEvent::Oversize:
      ++stats_.oversize;
      break;
    case DecodeEvent::Malformed:
      ++stats_.malformed;
      break;
    default:
      break;
  }
  return why;
}

DecodeEvent Decoder::feed(std::uint8_t b) {
  switch (state_) {
    case State::Idle:
      if (b == '$') {
        state_ = State::Preamble;
      } else {
        ++stats_.skipped_bytes;
      }
      return DecodeEvent::None;

    case State::Preamble:
      if (b == 'M') {
        state_ = State::V1Direction;
      } else if (b == 'X') {
        state_ = State::V2Direction;
      } else if (b == '$') {
        ++stats_.skipped_bytes;  // the earlier '$' was noise; this one may start a frame
      } else {
        stats_.skipped_bytes += 2;
        state_ = State::Idle;
      }
      return DecodeEvent::None;

    case State::V1Direction:
    case State::V2Direction:
      if (!isDirection(b)) {
        stats_.skipped_bytes += 3;
        state_ = (b == '$') ? State::Preamble : State::Idle;
        return DecodeEvent::None;
      }
      direction_ = static_cast<Direction>(b);
      state_ = (state_ == State::V1Direction) ? State::V1Size : State::V2Flag;
      return DecodeEvent::None;

    case State::V1Size:
      expected_ = b;
      check_ = b;
      jumbo_ = (b == 0xFF);
      state_ = State::V1Cmd;
      return DecodeEvent::None;

    case State::V1Cmd: {
      cmd_ = b;
      check_ ^= b;
      if (jumbo_) {
        // a host never sends jumbo frames, and a device must not accept them
        if (direction_ == Direction::Request) return fail(DecodeEvent::Malformed);
        state_ = State::V1JumboLenLo;
        return DecodeEvent::None;
      }
      break;  // header complete: check the size below
    }

    case State::V1JumboLenLo:
      expected_ = b;
      check_ ^= b;
      state_ = State::V1JumboLenHi;
      return DecodeEvent::None;

    case State::V1JumboLenHi:
      expected_ |= static_cast<std::size_t>(b) << 8;
      check_ ^= b;
      break;  // header complete

    case State::V1Payload:
      buffer_[received_++] = b;
      check_ ^= b;
      if (received_ == expected_) state_ = State::V1Checksum;
      return DecodeEvent::None;

    case State::V1Checksum:
      state_ = State::Idle;
      if (b != check_) return fail(DecodeEvent::ChecksumError);
      return finishV1();

    case State::V2Flag:
      flags_ = b;
      check_ = crc8DvbS2(0, b);
      state_ = State::V2CmdLo;
      return DecodeEvent::None;

    case State::V2CmdLo:
      cmd_ = b;
      check_ = crc8DvbS2(check_, b);
      state_ = State::V2CmdHi;
      return DecodeEvent::None;

    case State::V2CmdHi:
      cmd_ = static_cast<std::uint16_t>(cmd_ | (b << 8));
      check_ = crc8DvbS2(check_, b);
      state_ = State::V2LenLo;
      return DecodeEvent::None;

    case State::V2LenLo:
      expected_ = b;
      check_ = crc8DvbS2(check_, b);
      state_ = State::V2LenHi;
      return DecodeEvent::None;

    case State::V2LenHi:
      expected_ |= static_cast<std::size_t>(b) << 8;
      check_ = crc8DvbS2(check_, b);
      if (expected_ > max_payload_) return fail(DecodeEvent::Oversize);
      received_ = 0;
      state_ = expected_ ? State::V2Payload : State::V2Crc;
      return DecodeEvent::None;

    case State::V2Payload:
      buffer_[received_++] = b;
      check_ = crc8DvbS2(check_, b);
      if (received_ == expected_) state_ = State::V2Crc;
      return DecodeEvent::None;

    case State::V2Crc:
      state_ = State::Idle;
      if (b != check_) return fail(DecodeEvent::ChecksumError);
      return finishV2();
  }

  // a v1 header (plain or jumbo) just completed
  const std::size_t limit = max_payload_ + (cmd_ == kV2OverV1Cmd ? kEnvelopeExtra : 0);
  if (expected_ > limit) return fail(DecodeEvent::Oversize);
  received_ = 0;
  state_ = expected_ ? State::V1Payload : State::V1Checksum;
  return DecodeEvent::None;
}

std::size_t Decoder::takeWholeFrame(std::span<const std::uint8_t> b) {
  constexpr std::size_t kV1Overhead = 6, kV2Overhead = 9;
  if (b.size() < kV1Overhead || b[0] != '$' || !isDirection(b[2])) return 0;
  if (b[1] == 'X') {
    if (b.size() < kV2Overhead) return 0;
    const std::size_t len = b[6] | (static_cast<std::size_t>(b[7]) << 8);
    if (len > max_payload_ || b.size() < kV2Overhead + len) return 0;
    if (crc8DvbS2(0, b.subspan(3, 5 + len)) != b[8 + len]) return 0;
    direction_ = static_cast<Direction>(b[2]);
    flags_ = b[3];
    cmd_ = static_cast<std::uint16_t>(b[4] | (b[5] << 8));
    expected_ = received_ = len;
    copyPayload(buffer_.data(), b.data() + 8, len);
    finishV2();
    return kV2Overhead + len;
  }
  if (b[1] != 'M') return 0;
  const std::size_t len = b[3];
  // jumbo and v2-in-v1 frames take the byte path, which checks what they need
  if (len == 0xFF || b[4] == kV2OverV1Cmd || len > max_payload_ || b.size() < kV1Overhead + len)
    return 0;
  if (xorChecksum(static_cast<std::uint8_t>(b[3] ^ b[4]), b.subspan(5, len)) != b[5 + len])
    return 0;
  direction_ = static_cast<Direction>(b[2]);
  cmd_ = b[4];
  jumbo_ = false;
  expected_ = received_ = len;
  copyPayload(buffer_.data(), b.data() + 5, len);
  finishV1();
  return kV1Overhead + len;
}

std::size_t Decoder::feed(std::span<const std::uint8_t> bytes, DecodeEvent& event) {
  std::size_t i = 0;
  if (state_ == State::Idle) {
    // the common case on a quiet link: the bytes hold one whole frame
    if (const std::size_t n = takeWholeFrame(bytes)) {
      event = DecodeEvent::Frame;
      return n;
    }
  }
  while (i < bytes.size()) {
    const bool v1 = state_ == State::V1Payload;
    if (v1 || state_ == State::V2Payload) {
      const std::size_t run = std::min(expected_ - received_, bytes.size() - i);
      const auto chunk = bytes.subspan(i, run);
      std::memcpy(buffer_.data() + received_, chunk.data(), run);
      check_ = v1 ? xorChecksum(check_, chunk) : crc8DvbS2(check_, chunk);
      received_ += run;
      i += run;
      if (received_ == expected_) state_ = v1 ? State::V1Checksum : State::V2Crc;
      continue;
    }
    const DecodeEvent e = feed(bytes[i++]);
    if (e != DecodeEvent::None) {
      event = e;
      return i;
    }
  }
  event = DecodeEvent::None;
  return i;
}

DecodeEvent Decoder::finishV1() {
  if (cmd_ != kV2OverV1Cmd) {
    frame_ = FrameView{jumbo_ ? Version::V1Jumbo : Version::V1, direction_, 0, cmd_,
                       std::span<const std::uint8_t>(buffer_.data(), expected_)};
    ++stats_.frames;
    return DecodeEvent::Frame;
  }
  // v2 envelope: flag, cmd16, len16, payload, crc8 must fill the v1 payload exactly
  if (expected_ < kEnvelopeExtra) return fail(DecodeEvent::Malformed);
  const std::size_t inner_len = buffer_[3] | (static_cast<std::size_t>(buffer_[4]) << 8);
  if (inner_len + kEnvelopeExtra != expected_) return fail(DecodeEvent::Malformed);
  if (inner_len > max_payload_) return fail(DecodeEvent::Oversize);
  const std::uint8_t crc =
      crc8DvbS2(0, std::span<const std::uint8_t>(buffer_.data(), inner_len + 5));
  if (crc != buffer_[inner_len + 5]) return fail(DecodeEvent::ChecksumError);
  const auto inner_cmd = static_cast<std::uint16_t>(buffer_[1] | (buffer_[2] << 8));
  frame_ = FrameView{Version::V2OverV1, direction_, buffer_[0], inner_cmd,
                     std::span<const std::uint8_t>(buffer_.data() + 5, inner_len)};
  ++stats_.frames;
  return DecodeEvent::Frame;
}

DecodeEvent Decoder::finishV2() {
  frame_ = FrameView{Version::V2, direction_, flags_, cmd_,
                     std::span<const std::uint8_t>(buffer_.data(), expected_)};
  ++stats_.frames;
  return DecodeEvent::Frame;
}

}  // namespace msp
