// The virtual FC's INAV HITL: MSP_SIMULATOR frames, and the on-board pilot they drive.
#include <algorithm>

#include "neatpilot/hil/backends/inav_units.hpp"
#include "neatpilot/hil/fc/virtual_fc.hpp"
#include "neatpilot/msp/fc_flags.hpp"
#include "neatpilot/sim/units.hpp"

namespace hil {

// the on-board network, at its own rate, from the frame's raw IMU; its state clears whenever
// the FC is disarmed, as the firmware glue clears it when the network takes over
void VirtualFc::runOnboard(const msp::SimulatorRequest& req) {
  const bool armed = core_.armed();
  if (!armed) {
    if (onboard_was_armed_) onboard_->reset();
    onboard_was_armed_ = false;
    onboard_count_ = 0;
    onboard_integral_.setZero();
    return;
  }
  onboard_was_armed_ = true;
  const bool first_step = onboard_count_ == 0;
  if (onboard_count_++ % onboard_every_ != 0) return;
  std::array<std::int16_t, 16> in{req.acc_millig[0],   req.acc_millig[1],   req.acc_millig[2],
                                  req.gyro_dps_x16[0], req.gyro_dps_x16[1], req.gyro_dps_x16[2]};
  // position inputs come from the GPS fix, as a real FC would have them; without one they read 0
  if (req.gps_fix_type >= 2) {
    const sim::Vec3 position = enuFromInavGps(req);
    const sim::Vec3 velocity = enuVelocityFromInavGps(req);
    const sim::Vec3 target = onboard_->target_m();
    const auto extras = onboard_->extras();
    std::size_t values = 0;
    for (const auto e : extras) values += static_cast<std::size_t>(extraInputValues(e));
    if (6 + values <= in.size()) {
      // the glue integrates from its second step on, as the host pilot does from its first dt
      const double dt_s = first_step ? 0.0 : onboard_every_ / rt_.config.loop_hz;
      assembleFirmwareExtras(extras, {core_.attitude(), position, velocity, target}, dt_s,
                             onboard_integral_, &in[6]);
    }
  }
  onboard_->step(in.data(), onboard_rc_.data());
  applyOnboardSticks();
}

void VirtualFc::applyOnboardSticks() {
  std::array<std::uint16_t, 8> ch = host_rc_;
  auto us = [](std::int16_t v) {
    return static_cast<std::uint16_t>(std::clamp<int>(v, 1000, 2000));
  };
  ch[0] = us(onboard_rc_[3]);  // roll
  ch[1] = us(onboard_rc_[2]);  // pitch
  ch[2] = us(onboard_rc_[0]);  // throttle
  ch[3] = us(onboard_rc_[1]);  // yaw
  core_.receiveRc(ch, now_s_);
}

// the estimate in INAV's units, converted once per attitude update
const std::array<std::int16_t, 3>& VirtualFc::attitudeDecideg() {
  if (attitude_decideg_of_ != core_.attitudeUpdates()) {
    attitude_decideg_ = inavAttitudeDecideg(core_.attitudeEuler());
    attitude_decideg_of_ = core_.attitudeUpdates();
  }
  return attitude_decideg_;
}

// INAV's HITL: ENABLE turns HITL on (and sensor data, when present, replaces the sensors); a
// request without ENABLE leaves HITL and disarms.
MspResult VirtualFc::simulator(const msp::FrameView& request, msp::Writer& w) {
  const auto req = msp::SimulatorRequest::decode(request.payload);
  if (!req) return MspResult::Error;
  ++stats_.simulator_frames;
  if (!(req->flags & msp::sim_flag::kEnable)) {
    if (hitl_) core_.disarm();
    hitl_ = false;
  } else {
    hitl_ = true;
    if (req->has_sensor_data) {
      const sim::Vec3 acc = sim::Vec3(req->acc_millig[0], req->acc_millig[1], req->acc_millig[2]) *
                            (sim::kStandardGravity / 1000.0);
      const sim::Vec3 gyro =
          sim::Vec3(req->gyro_dps_x16[0], req->gyro_dps_x16[1], req->gyro_dps_x16[2]) *
          (sim::kDegToRad / 16.0);
      core_.setSensors(gyro, acc);
      baro_pa_ = req->baro_pa;
      if (onboard_) runOnboard(*req);
      if (lockstep_) runLoop(now_s_ + rt_.dt_s);
    }
  }
  msp::SimulatorReply r;
  const auto& mix = core_.mixerInput();
  r.stabilized = {saturateI16(mix.roll * 1000), saturateI16(mix.pitch * 1000),
                  saturateI16(mix.yaw * 1000),
                  saturateI16(core_.armed() ? mix.throttle * 1000 - 500 : -500)};
  r.status = static_cast<std::uint8_t>((stats_.simulator_frames & 0x07) |
                                       (core_.armed() ? msp::SimulatorReply::kStatusArmed : 0));
  r.attitude_decideg = attitudeDecideg();
  r.encode(w);
  return MspResult::Ack;
}

}  // namespace hil
