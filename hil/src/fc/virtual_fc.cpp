#include "neatpilot/hil/fc/virtual_fc.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "neatpilot/hil/backends/inav_setup.hpp"
#include "neatpilot/hil/backends/inav_units.hpp"
#include "neatpilot/msp/encoder.hpp"
#include "neatpilot/msp/fc_flags.hpp"
#include "neatpilot/sim/units.hpp"

namespace hil {
namespace {

using sim::kDegToRad;
constexpr std::uint8_t kBoxArm = 0, kBoxAngle = 1, kBoxFailsafe = 27;  // permanent box ids
constexpr std::array<std::uint8_t, 3> kBoxIds{kBoxArm, kBoxAngle, kBoxFailsafe};
constexpr std::size_t kModeRangeSlots = 20;

// Betaflight blockers onto INAV's armingFlags bits, for MSP2_INAV_STATUS
constexpr std::pair<std::uint32_t, std::uint32_t> kInavBlockers[] = {
    {arming_block::kFailsafe, 1u << 7},     // FAILSAFE_SYSTEM
    {arming_block::kAngle, 1u << 8},        // NOT_LEVEL
    {arming_block::kCalibrating, 1u << 9},  // SENSORS_CALIBRATING
    {arming_block::kArmSwitch, 1u << 14},   // ARM_SWITCH
    {arming_block::kRxFailsafe, 1u << 18},  // RC_LINK
    {arming_block::kThrottle, 1u << 19},    // THROTTLE
    {arming_block::kMsp, 1u << 26},         // INVALID_SETTING: the nearest INAV has
};

// rounded half up by truncation: the value is positive, and four lround calls per MSP_MOTOR
// reply showed in the closed loop's profile
std::uint16_t motorUs(double normalised) {
  return static_cast<std::uint16_t>(1000.5 + 1000.0 * std::clamp(normalised, 0.0, 1.0));
}

}  // namespace

VirtualFc::VirtualFc(const VirtualFcRuntime& runtime, bool lockstep)
    : rt_(runtime),
      lockstep_(lockstep),
      core_(runtime),
      decoder_(msp::kFcMaxRequestPayload),
      arm_min_us_(runtime.config.arm_min_us),
      arm_max_us_(runtime.config.arm_max_us) {}

void VirtualFc::setOnboardPilot(OnboardPilot* pilot, int every_loops) {
  onboard_ = pilot;
  onboard_every_ = std::max(1, every_loops);
  onboard_count_ = 0;
  onboard_was_armed_ = false;
  onboard_integral_.setZero();
  if (onboard_) onboard_->reset();
}

void VirtualFc::clearArmRange() {
  arm_min_us_ = arm_max_us_ = 0;
  core_.setArmRange(0, 0);
}

void VirtualFc::reboot() {
  core_.reset();
  core_.setArmRange(arm_min_us_, arm_max_us_);
  now_s_ = 0;
  hitl_ = false;
  attitude_decideg_of_ = ~std::uint64_t{0};
  baro_pa_ = sim::isa::kSeaLevelPa;
  motor_test_us_.fill(1000);  // settings such as receiver_type survive a reboot, as saved ones do
  decoder_.reset();
}

void VirtualFc::runLoop(double now_s) {
  now_s_ = now_s;
  core_.update(now_s);
  ++stats_.loops;
}

std::array<double, 4> VirtualFc::motorOutputs() const {
  if (core_.armed()) return core_.motors();
  std::array<double, 4> test{};
  for (std::size_t i = 0; i < 4; ++i) test[i] = (motor_test_us_[i] - 1000.0) / 1000.0;
  return test;
}

void VirtualFc::receive(std::span<const std::uint8_t> bytes, msp::Transport& reply_to) {
  std::size_t pos = 0;
  while (pos < bytes.size()) {
    msp::DecodeEvent event;
    pos += decoder_.feed(bytes.subspan(pos), event);
    if (event != msp::DecodeEvent::Frame) continue;
    const msp::FrameView request = decoder_.frame();
    if (request.direction != msp::Direction::Request) continue;
    ++stats_.requests;
    msp::Writer w(payload_);
    const MspResult result = handle(request, w);
    reply(request, result, w.written(), reply_to);
    if (reboot_pending_) {
      reboot_pending_ = false;
      reboot();
    }
  }
}

void VirtualFc::reply(const msp::FrameView& request, MspResult result,
                      std::span<const std::uint8_t> payload, msp::Transport& reply_to) {
  if (result == MspResult::NoReply) return;
  if (request.version == msp::Version::V2 && (request.flags & msp::kFlagDontReply)) return;
  const bool ok = result == MspResult::Ack;
  if (!ok) ++stats_.error_replies;
  const auto body = ok ? payload : std::span<const std::uint8_t>{};
  const msp::FrameHeader h{msp::replyVersionFor(request.version, body.size()),
                           ok ? msp::Direction::Response : msp::Direction::Error, request.cmd, 0};
  if (const auto n = msp::encodeFrame(h, body, frame_)) {
    reply_to.write(std::span<const std::uint8_t>(frame_.data(), *n));
  }
}

msp::StatusFields VirtualFc::statusFields() const {
  msp::StatusFields s;
  s.cycle_time_us = static_cast<std::uint16_t>(std::lround(rt_.dt_s * 1e6));
  s.sensors = (1u << 0) | (1u << 1) | (1u << 5);  // acc, baro, gyro
  std::uint32_t modes = 0;
  if (core_.armed()) modes |= 1u << 0;
  if (rt_.config.mode == FlightMode::Angle) modes |= 1u << 1;
  if (core_.failsafeActive()) modes |= 1u << 2;
  s.mode_flags = modes;
  s.has_arming_flags = true;
  s.cpu_load_percent = 0;
  s.pid_profile_count = 1;
  s.arming_disable_flag_count = arming_block::kFlagCount;
  s.arming_disable_flags = core_.armingDisableFlags();
  s.rate_profile_count = 1;
  s.battery_profile_count = 1;
  return s;
}

std::uint32_t VirtualFc::inavArmingFlags() const {
  std::uint32_t flags = 0;
  if (core_.armed()) flags |= msp::kInavArmed | (1u << 3);  // ARMED, WAS_EVER_ARMED
  if (hitl_) flags |= msp::kInavSimulatorModeHitl;
  for (const auto& [bf, inav] : kInavBlockers) {
    if (core_.armingDisableFlags() & bf) flags |= inav;
  }
  return flags;
}

MspResult VirtualFc::handle(const msp::FrameView& req, msp::Writer& w) {
  using namespace msp;
  switch (req.cmd) {
    case id::kApiVersion:
      ApiVersion{0, 1, 46}.encode(w);
      return MspResult::Ack;
    case id::kFcVariant:
      FcVariant{kVirtualFcVariant}.encode(w);
      return MspResult::Ack;
    case id::kFcVersion:
      FcVersion{0, 1, 0, ""}.encode(w);
      return MspResult::Ack;
    case id::kBoardInfo: {
      BoardInfo b;
      b.board_id = kVirtualFcVariant;
      b.target_name = kVirtualFcTarget;
      b.has_details = true;
      b.board_name = "neatpilot virtual FC";
      b.manufacturer_id = "NPLT";
      b.gyro_rate_hz = static_cast<std::uint16_t>(std::lround(rt_.config.loop_hz));
      b.encode(w);
      return MspResult::Ack;
    }
    case id::kBuildInfo:
      BuildInfo{__DATE__, __TIME__, "npvfc01"}.encode(w);
      return MspResult::Ack;
    case id::kStatus:
      Status{statusFields()}.encode(w);
      return MspResult::Ack;
    case id::kStatusEx:
      StatusEx{statusFields()}.encode(w);
      return MspResult::Ack;
    case id::kInavStatus: {
      InavStatus s;
      s.cycle_time_us = static_cast<std::uint16_t>(std::lround(rt_.dt_s * 1e6));
      s.sensors = (1u << 0) | (1u << 1);
      s.arming_flags = inavArmingFlags();
      s.encode(w);
      // the active-box mask written in place: backends poll this in the closed loop, which
      // allocates nothing
      w.u8(static_cast<std::uint8_t>(statusFields().mode_flags & 0xFF));
      for (int i = 1; i < 8; ++i) w.u8(0);
      return MspResult::Ack;
    }
    case id::kBoxIds:
      BoxIds{{kBoxIds.begin(), kBoxIds.end()}}.encode(w);
      return MspResult::Ack;
    case id::kBoxNames:
      BoxNames{{"ARM", "ANGLE", "FAILSAFE"}}.encode(w);
      return MspResult::Ack;
    case id::kModeRanges: {
      ModeRanges m;
      m.ranges.resize(kModeRangeSlots);
      if (arm_min_us_ < arm_max_us_) {
        m.ranges[0] = {kBoxArm, 0, modeRangeStepFromUs(arm_min_us_),
                       modeRangeStepFromUs(arm_max_us_)};
        // configured for angle mode, this FC is in it whenever it is armed: as an INAV board
        // with ANGLE on the arming range
        if (rt_.config.mode == FlightMode::Angle) {
          m.ranges[1] = {kBoxAngle, 0, modeRangeStepFromUs(arm_min_us_),
                         modeRangeStepFromUs(arm_max_us_)};
        }
      }
      m.encode(w);
      return MspResult::Ack;
    }
    case id::kCommonMotorMixer:  // its mixer is Quad X, as provisioning sets INAV's
      MotorMixer{quadXMixer()}.encode(w);
      return MspResult::Ack;
    case id::kInavMixer: {
      InavMixer m;
      m.max_motors = 4;
      m.encode(w);
      return MspResult::Ack;
    }
    case id::kSetModeRange: {
      const auto m = SetModeRange::decode(req.payload);
      if (!m || m->slot >= kModeRangeSlots) return MspResult::Error;
      // only ARM on AUX1 drives this FC; other ranges are accepted and have no effect
      if (m->range.permanent_id == kBoxArm && m->range.aux_index == 0 && m->range.enabled()) {
        arm_min_us_ = modeRangeUsFromStep(m->range.start_step);
        arm_max_us_ = modeRangeUsFromStep(m->range.end_step);
        core_.setArmRange(arm_min_us_, arm_max_us_);
      }
      return MspResult::Ack;
    }
    case id::kRxMap:
      RxMap{{0, 1, 3, 2, 4, 5, 6, 7}, 8}.encode(w);  // AETR
      return MspResult::Ack;
    case id::kRc: {
      Rc rc;
      rc.count = static_cast<std::uint8_t>(kChannels);
      for (std::size_t i = 0; i < kChannels; ++i)
        rc.channel_us[i] = static_cast<std::uint16_t>(std::lround(core_.channels()[i]));
      rc.encode(w);
      return MspResult::Ack;
    }
    case id::kSetRawRc: {
      const auto rc = SetRawRc::decode(req.payload);
      if (!rc) return MspResult::Error;
      // with another receiver configured, MSP RC is accepted and ignored, as INAV does
      if (receiver_type_ == kInavReceiverMsp) {
        std::copy_n(rc->channel_us.begin(), std::min<std::size_t>(rc->count, host_rc_.size()),
                    host_rc_.begin());
        if (onboard_ && core_.armed()) {
          applyOnboardSticks();
        } else {
          core_.receiveRc(std::span<const std::uint16_t>(rc->channel_us.data(), rc->count), now_s_);
        }
      }
      return MspResult::Ack;
    }
    case id::kCommonSetting: {
      const auto m = CommonSetting::decode(req.payload);
      if (m && m->name == "throttle_idle") {  // its idle, as INAV's float percent
        const auto pct = static_cast<float>(rt_.config.motor_idle * 100.0);
        std::array<std::uint8_t, 4> bytes{};
        std::memcpy(bytes.data(), &pct, 4);
        w.bytes(bytes);
        return MspResult::Ack;
      }
      if (m && (m->name == "max_angle_inclination_rll" || m->name == "max_angle_inclination_pit")) {
        w.u16(static_cast<std::uint16_t>(std::lround(rt_.config.angle_limit_deg * 10)));
        return MspResult::Ack;
      }
      if (m && m->name == "gps_provider") {  // its fix comes in HITL frames, as INAV's MSP GPS
        w.u8(static_cast<std::uint8_t>(kInavGpsProviderMsp));
        return MspResult::Ack;
      }
      if (!m || m->name != "receiver_type") return MspResult::Error;
      w.u8(receiver_type_);
      return MspResult::Ack;
    }
    case id::kFeatureConfig:
      // GPS: the fix of a HITL frame reaches the on-board pilot
      FeatureConfig{FeatureConfig::kGps}.encode(w);
      return MspResult::Ack;
    case id::kCommonSetSetting: {
      const auto m = SetCommonSetting::decode(req.payload);
      if (!m || m->name != "receiver_type" || m->value.size() != 1 || m->value[0] > 3)
        return MspResult::Error;
      receiver_type_ = m->value[0];
      return MspResult::Ack;
    }
    case id::kMotor: {
      Motor m;
      m.count = 8;
      const auto out = motorOutputs();
      for (std::size_t i = 0; i < 4; ++i)
        m.value[i] = core_.armed() ? motorUs(out[i]) : motor_test_us_[i];
      m.encode(w);
      return MspResult::Ack;
    }
    case id::kSetMotor: {
      const auto m = SetMotor::decode(req.payload);
      if (!m) return MspResult::Error;
      if (core_.armed()) return MspResult::Error;  // motor test only while disarmed
      for (std::size_t i = 0; i < 4; ++i)
        motor_test_us_[i] = std::clamp<std::uint16_t>(m->value[i], 1000, 2000);
      return MspResult::Ack;
    }
    case id::kRawImu: {
      // Betaflight 4.5 units: acc 2048 LSB per g, gyro 16.384 LSB per deg/s
      RawImu imu;
      for (int i = 0; i < 3; ++i) {
        const auto axis = static_cast<std::size_t>(i);
        imu.acc[axis] = saturateI16(core_.acc()[i] / sim::kStandardGravity * 2048.0);
        imu.gyro[axis] = saturateI16(core_.gyro()[i] / kDegToRad * 16.384);
      }
      imu.encode(w);
      return MspResult::Ack;
    }
    case id::kAttitude: {
      const auto& a = attitudeDecideg();
      Attitude{a[0], a[1], static_cast<std::int16_t>(a[2] / 10)}.encode(w);
      return MspResult::Ack;
    }
    case id::kAltitude: {
      const double altitude_m = sim::isa::altitudeM(baro_pa_);
      Altitude{static_cast<std::int32_t>(std::lround(altitude_m * 100)), 0, false, 0}.encode(w);
      return MspResult::Ack;
    }
    case id::kSetArmingDisabled: {
      const auto m = SetArmingDisabled::decode(req.payload);
      if (!m) return MspResult::Error;
      core_.setArmingDisabledByMsp(m->disable);
      if (m->disable && core_.armed()) core_.disarm();
      return MspResult::Ack;
    }
    case id::kReboot: {
      const auto m = Reboot::decode(req.payload);
      if (m && m->has_mode && m->mode != 0) return MspResult::Error;  // no bootloader here
      w.u8(0);
      reboot_pending_ = true;  // after the reply, as a real board does
      return MspResult::Ack;
    }
    case id::kEepromWrite:
    case id::kAccCalibration:
      return MspResult::Ack;
    case id::kInavSimulator:
      return handleSimulator(req.payload, w);
    default:
      return MspResult::Unknown;
  }
}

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

// INAV's HITL: ENABLE turns HITL on (and sensor data, when present, replaces the sensors); a
// request without ENABLE leaves HITL and disarms.
const std::array<std::int16_t, 3>& VirtualFc::attitudeDecideg() {
  if (attitude_decideg_of_ != core_.attitudeUpdates()) {
    attitude_decideg_ = inavAttitudeDecideg(core_.attitudeEuler());
    attitude_decideg_of_ = core_.attitudeUpdates();
  }
  return attitude_decideg_;
}

MspResult VirtualFc::handleSimulator(msp::Payload payload, msp::Writer& w) {
  const auto req = msp::SimulatorRequest::decode(payload);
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
          (kDegToRad / 16.0);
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
