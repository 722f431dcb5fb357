// libFuzzer target: arbitrary bytes through the MSP decoder and every typed message decoder.
// Invariants: no crash or sanitizer report; every frame respects the decoder's limit; a decoded
// frame re-encoded in its own framing decodes to the same frame.
#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "neatpilot/msp/framing/decoder.hpp"
#include "neatpilot/msp/framing/encoder.hpp"
#include "neatpilot/msp/messages.hpp"

namespace {

void decodeAllMessages(msp::Payload p) {
  (void)msp::ApiVersion::decode(p);
  (void)msp::FcVariant::decode(p);
  (void)msp::FcVersion::decode(p);
  (void)msp::BoardInfo::decode(p);
  (void)msp::BuildInfo::decode(p);
  (void)msp::Status::decode(p);
  (void)msp::StatusEx::decode(p);
  (void)msp::InavStatus::decode(p);
  (void)msp::RawImu::decode(p);
  (void)msp::Motor::decode(p);
  (void)msp::Rc::decode(p);
  (void)msp::Attitude::decode(p);
  (void)msp::Altitude::decode(p);
  (void)msp::RxMap::decode(p);
  (void)msp::BoxIds::decode(p);
  (void)msp::BoxNames::decode(p);
  (void)msp::ModeRanges::decode(p);
  (void)msp::SetModeRange::decode(p);
  (void)msp::SetRawRc::decode(p);
  (void)msp::SetMotor::decode(p);
  (void)msp::Reboot::decode(p);
  (void)msp::SetArmingDisabled::decode(p);
  (void)msp::SimulatorRequest::decode(p);
  (void)msp::SimulatorReply::decode(p);
}

void checkReencode(const msp::FrameView& f) {
  static std::array<std::uint8_t, msp::kMaxFrame> buf;
  const auto n = msp::encodeFrame({f.version, f.direction, f.cmd, f.flags}, f.payload, buf);
  if (!n) return;  // e.g. a v1 frame whose payload needs jumbo; nothing to compare
  msp::Decoder again;
  int frames = 0;
  for (std::size_t i = 0; i < *n; ++i) {
    if (again.feed(buf[i]) == msp::DecodeEvent::Frame) {
      ++frames;
      const auto& g = again.frame();
      if (g.cmd != f.cmd || g.direction != f.direction || g.payload.size() != f.payload.size() ||
          (f.payload.size() &&
           std::memcmp(g.payload.data(), f.payload.data(), f.payload.size()) != 0)) {
        std::abort();
      }
    }
  }
  if (frames != 1) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  msp::Decoder host_side(msp::kMaxPayload);
  msp::Decoder device_side(msp::kFcMaxRequestPayload);
  msp::Decoder bulk(msp::kMaxPayload);
  std::size_t bulk_pos = 0;
  for (std::size_t i = 0; i < size; ++i) {
    const auto e = host_side.feed(data[i]);
    if (e != msp::DecodeEvent::None) {
      // the bulk path must stop at the very same byte with the same event and frame
      msp::DecodeEvent be = msp::DecodeEvent::None;
      while (bulk_pos < size && be == msp::DecodeEvent::None) {
        bulk_pos += bulk.feed(std::span<const std::uint8_t>(data + bulk_pos, size - bulk_pos), be);
      }
      if (be != e || bulk_pos != i + 1) std::abort();
      if (e == msp::DecodeEvent::Frame) {
        const auto& f = host_side.frame();
        const auto& g = bulk.frame();
        if (f.cmd != g.cmd || f.payload.size() != g.payload.size() ||
            (f.payload.size() &&
             std::memcmp(f.payload.data(), g.payload.data(), f.payload.size()) != 0)) {
          std::abort();
        }
        if (f.payload.size() > host_side.maxPayload()) std::abort();
        decodeAllMessages(f.payload);
        checkReencode(f);
      }
    }
    if (device_side.feed(data[i]) == msp::DecodeEvent::Frame &&
        device_side.frame().payload.size() > msp::kFcMaxRequestPayload) {
      std::abort();
    }
  }
  return 0;
}
