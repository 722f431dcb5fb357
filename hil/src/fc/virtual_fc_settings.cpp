// The virtual FC's MSP handlers: settings and the board's configuration, answered as an INAV
// board set up by neatpilot's provisioning answers them.
#include <array>
#include <cmath>
#include <cstring>

#include "neatpilot/hil/backends/inav_setup.hpp"
#include "neatpilot/hil/fc/virtual_fc.hpp"

namespace hil {

MspResult VirtualFc::motorMixer(const msp::FrameView&, msp::Writer& w) {
  msp::MotorMixer{quadXMixer()}.encode(w);  // its mixer is Quad X, as provisioning sets INAV's
  return MspResult::Ack;
}

MspResult VirtualFc::inavMixer(const msp::FrameView&, msp::Writer& w) {
  msp::InavMixer m;
  m.max_motors = 4;
  m.encode(w);
  return MspResult::Ack;
}

MspResult VirtualFc::rxMap(const msp::FrameView&, msp::Writer& w) {
  msp::RxMap{{0, 1, 3, 2, 4, 5, 6, 7}, 8}.encode(w);  // AETR
  return MspResult::Ack;
}

MspResult VirtualFc::featureConfig(const msp::FrameView&, msp::Writer& w) {
  // GPS: the fix of a HITL frame reaches the on-board pilot
  msp::FeatureConfig{msp::FeatureConfig::kGps}.encode(w);
  return MspResult::Ack;
}

MspResult VirtualFc::commonSetting(const msp::FrameView& req, msp::Writer& w) {
  const auto m = msp::CommonSetting::decode(req.payload);
  if (!m) return MspResult::Error;
  if (m->name == "throttle_idle") {  // its idle, as INAV's float percent
    const auto pct = static_cast<float>(rt_.config.motor_idle * 100.0);
    std::array<std::uint8_t, 4> bytes{};
    std::memcpy(bytes.data(), &pct, 4);
    w.bytes(bytes);
    return MspResult::Ack;
  }
  if (m->name == "max_angle_inclination_rll" || m->name == "max_angle_inclination_pit") {
    w.u16(static_cast<std::uint16_t>(std::lround(rt_.config.angle_limit_deg * 10)));
    return MspResult::Ack;
  }
  if (m->name == "gps_provider") {  // its fix comes in HITL frames, as INAV's MSP GPS
    w.u8(static_cast<std::uint8_t>(kInavGpsProviderMsp));
    return MspResult::Ack;
  }
  if (m->name != "receiver_type") return MspResult::Error;
  w.u8(receiver_type_);
  return MspResult::Ack;
}

MspResult VirtualFc::commonSetSetting(const msp::FrameView& req, msp::Writer&) {
  const auto m = msp::SetCommonSetting::decode(req.payload);
  if (!m || m->name != "receiver_type" || m->value.size() != 1 || m->value[0] > 3) {
    return MspResult::Error;
  }
  receiver_type_ = m->value[0];
  return MspResult::Ack;
}

MspResult VirtualFc::rebootRequest(const msp::FrameView& req, msp::Writer& w) {
  const auto m = msp::Reboot::decode(req.payload);
  if (m && m->has_mode && m->mode != 0) return MspResult::Error;  // no bootloader here
  w.u8(0);
  reboot_pending_ = true;  // after the reply, as a real board does
  return MspResult::Ack;
}

// saving settings and calibrating the accelerometer: nothing to do on a virtual board
MspResult VirtualFc::acknowledge(const msp::FrameView&, msp::Writer&) {
  return MspResult::Ack;
}

}  // namespace hil
