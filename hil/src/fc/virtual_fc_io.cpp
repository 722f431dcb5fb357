// The virtual FC's MSP handlers: sticks in, motors out, and its sensors as it reads them.
#include <algorithm>
#include <cmath>

#include "neatpilot/hil/backends/inav_units.hpp"
#include "neatpilot/hil/fc/virtual_fc.hpp"
#include "neatpilot/sim/units.hpp"

namespace hil {
namespace {

// rounded half up by truncation: the value is positive, and four lround calls per MSP_MOTOR
// reply showed in the closed loop's profile
std::uint16_t motorUs(double normalised) {
  return static_cast<std::uint16_t>(1000.5 + 1000.0 * std::clamp(normalised, 0.0, 1.0));
}

}  // namespace

MspResult VirtualFc::rc(const msp::FrameView&, msp::Writer& w) {
  msp::Rc rc;
  rc.count = static_cast<std::uint8_t>(kChannels);
  for (std::size_t i = 0; i < kChannels; ++i) {
    rc.channel_us[i] = static_cast<std::uint16_t>(std::lround(core_.channels()[i]));
  }
  rc.encode(w);
  return MspResult::Ack;
}

MspResult VirtualFc::setRawRc(const msp::FrameView& req, msp::Writer&) {
  const auto rc = msp::SetRawRc::decode(req.payload);
  if (!rc) return MspResult::Error;
  // with another receiver configured, MSP RC is accepted and ignored, as INAV does
  if (receiver_type_ != msp::kInavReceiverMsp) return MspResult::Ack;
  std::copy_n(rc->channel_us.begin(), std::min<std::size_t>(rc->count, host_rc_.size()),
              host_rc_.begin());
  if (onboard_ && core_.armed()) {
    applyOnboardSticks();
  } else {
    core_.receiveRc(std::span<const std::uint16_t>(rc->channel_us.data(), rc->count), now_s_);
  }
  return MspResult::Ack;
}

MspResult VirtualFc::motor(const msp::FrameView&, msp::Writer& w) {
  msp::Motor m;
  m.count = 8;
  const auto out = motorOutputs();
  for (std::size_t i = 0; i < 4; ++i) {
    m.value[i] = core_.armed() ? motorUs(out[i]) : motor_test_us_[i];
  }
  m.encode(w);
  return MspResult::Ack;
}

MspResult VirtualFc::setMotor(const msp::FrameView& req, msp::Writer&) {
  const auto m = msp::SetMotor::decode(req.payload);
  if (!m) return MspResult::Error;
  if (core_.armed()) return MspResult::Error;  // motor test only while disarmed
  for (std::size_t i = 0; i < 4; ++i) {
    motor_test_us_[i] = std::clamp<std::uint16_t>(m->value[i], 1000, 2000);
  }
  return MspResult::Ack;
}

MspResult VirtualFc::rawImu(const msp::FrameView&, msp::Writer& w) {
  // Betaflight 4.5 units: acc 2048 LSB per g, gyro 16.384 LSB per deg/s
  msp::RawImu imu;
  for (int i = 0; i < 3; ++i) {
    const auto axis = static_cast<std::size_t>(i);
    imu.acc[axis] = saturateI16(core_.acc()[i] / sim::kStandardGravity * 2048.0);
    imu.gyro[axis] = saturateI16(core_.gyro()[i] / sim::kDegToRad * 16.384);
  }
  imu.encode(w);
  return MspResult::Ack;
}

MspResult VirtualFc::attitude(const msp::FrameView&, msp::Writer& w) {
  const auto& a = attitudeDecideg();
  msp::Attitude{a[0], a[1], static_cast<std::int16_t>(a[2] / 10)}.encode(w);
  return MspResult::Ack;
}

MspResult VirtualFc::altitude(const msp::FrameView&, msp::Writer& w) {
  const double altitude_m = sim::isa::altitudeM(baro_pa_);
  msp::Altitude{static_cast<std::int32_t>(std::lround(altitude_m * 100)), 0, false, 0}.encode(w);
  return MspResult::Ack;
}

}  // namespace hil
