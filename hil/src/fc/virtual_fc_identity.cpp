// The virtual FC's MSP handlers: who it is.
#include <cmath>

#include "neatpilot/hil/fc/virtual_fc.hpp"

namespace hil {

MspResult VirtualFc::apiVersion(const msp::FrameView&, msp::Writer& w) {
  msp::ApiVersion{0, 1, 46}.encode(w);
  return MspResult::Ack;
}

MspResult VirtualFc::fcVariant(const msp::FrameView&, msp::Writer& w) {
  msp::FcVariant{kVirtualFcVariant}.encode(w);
  return MspResult::Ack;
}

MspResult VirtualFc::fcVersion(const msp::FrameView&, msp::Writer& w) {
  msp::FcVersion{0, 1, 0, ""}.encode(w);
  return MspResult::Ack;
}

MspResult VirtualFc::boardInfo(const msp::FrameView&, msp::Writer& w) {
  msp::BoardInfo b;
  b.board_id = kVirtualFcVariant;
  b.target_name = kVirtualFcTarget;
  b.has_details = true;
  b.board_name = "neatpilot virtual FC";
  b.manufacturer_id = "NPLT";
  b.gyro_rate_hz = static_cast<std::uint16_t>(std::lround(rt_.config.loop_hz));
  b.encode(w);
  return MspResult::Ack;
}

MspResult VirtualFc::buildInfo(const msp::FrameView&, msp::Writer& w) {
  msp::BuildInfo{__DATE__, __TIME__, "npvfc01"}.encode(w);
  return MspResult::Ack;
}

}  // namespace hil
