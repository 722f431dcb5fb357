#include "neatpilot/hil/fc/virtual_fc.hpp"

#include <algorithm>
#include <array>

#include "neatpilot/msp/framing/encoder.hpp"
#include "neatpilot/sim/units.hpp"

namespace hil {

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

std::span<const VirtualFc::HandlerEntry> VirtualFc::handlers() {
  using namespace msp;
  static constexpr auto kTable = [] {
    std::array table{
        // who it is
        HandlerEntry{id::kApiVersion, &VirtualFc::apiVersion},
        HandlerEntry{id::kFcVariant, &VirtualFc::fcVariant},
        HandlerEntry{id::kFcVersion, &VirtualFc::fcVersion},
        HandlerEntry{id::kBoardInfo, &VirtualFc::boardInfo},
        HandlerEntry{id::kBuildInfo, &VirtualFc::buildInfo},
        // status, modes and arming
        HandlerEntry{id::kStatus, &VirtualFc::status},
        HandlerEntry{id::kStatusEx, &VirtualFc::statusEx},
        HandlerEntry{id::kInavStatus, &VirtualFc::inavStatus},
        HandlerEntry{id::kBoxIds, &VirtualFc::boxIds},
        HandlerEntry{id::kBoxNames, &VirtualFc::boxNames},
        HandlerEntry{id::kModeRanges, &VirtualFc::modeRanges},
        HandlerEntry{id::kSetModeRange, &VirtualFc::setModeRange},
        HandlerEntry{id::kSetArmingDisabled, &VirtualFc::setArmingDisabled},
        // settings and configuration
        HandlerEntry{id::kCommonMotorMixer, &VirtualFc::motorMixer},
        HandlerEntry{id::kInavMixer, &VirtualFc::inavMixer},
        HandlerEntry{id::kRxMap, &VirtualFc::rxMap},
        HandlerEntry{id::kFeatureConfig, &VirtualFc::featureConfig},
        HandlerEntry{id::kCommonSetting, &VirtualFc::commonSetting},
        HandlerEntry{id::kCommonSetSetting, &VirtualFc::commonSetSetting},
        HandlerEntry{id::kReboot, &VirtualFc::rebootRequest},
        HandlerEntry{id::kEepromWrite, &VirtualFc::acknowledge},
        HandlerEntry{id::kAccCalibration, &VirtualFc::acknowledge},
        // sticks, motors and sensors
        HandlerEntry{id::kRc, &VirtualFc::rc},
        HandlerEntry{id::kSetRawRc, &VirtualFc::setRawRc},
        HandlerEntry{id::kMotor, &VirtualFc::motor},
        HandlerEntry{id::kSetMotor, &VirtualFc::setMotor},
        HandlerEntry{id::kRawImu, &VirtualFc::rawImu},
        HandlerEntry{id::kAttitude, &VirtualFc::attitude},
        HandlerEntry{id::kAltitude, &VirtualFc::altitude},
        // INAV's HITL
        HandlerEntry{id::kInavSimulator, &VirtualFc::simulator},
    };
    std::sort(table.begin(), table.end(),
              [](const HandlerEntry& a, const HandlerEntry& b) { return a.cmd < b.cmd; });
    return table;
  }();
  return kTable;
}

MspResult VirtualFc::handle(const msp::FrameView& request, msp::Writer& reply) {
  const auto table = handlers();
  const auto found =
      std::lower_bound(table.begin(), table.end(), request.cmd,
                       [](const HandlerEntry& e, std::uint16_t cmd) { return e.cmd < cmd; });
  if (found == table.end() || found->cmd != request.cmd) return MspResult::Unknown;
  return (this->*found->handle)(request, reply);
}

}  // namespace hil
