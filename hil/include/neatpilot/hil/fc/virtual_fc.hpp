// neatpilot's virtual flight controller as an MSP device: the flight core behind the subset of
// MSP that Betaflight and INAV speak, including INAV's HITL command MSP_SIMULATOR. It says who it
// is: FC_VARIANT "NPVF", board "NEATPILOT_VFC".
//
// Lockstep: each MSP_SIMULATOR frame that carries sensors runs exactly one loop and advances the
// FC's clock by one loop period. Real time: the owner calls runLoop() on its own clock and
// MSP_SIMULATOR only updates the held sensor values, as on a real board.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "neatpilot/hil/fc/flight_core.hpp"
#include "neatpilot/hil/fc/rc_channels.hpp"
#include "neatpilot/hil/pilots/onboard_pilot.hpp"
#include "neatpilot/msp/framing/decoder.hpp"
#include "neatpilot/msp/messages.hpp"
#include "neatpilot/msp/transport/transport.hpp"
#include "neatpilot/sim/units.hpp"

namespace hil {

inline constexpr const char* kVirtualFcVariant = "NPVF";
inline constexpr const char* kVirtualFcTarget = "NEATPILOT_VFC";

/// What a handler did with a request (Betaflight's mspResult_e).
enum class MspResult : std::uint8_t { Ack, Error, NoReply, Unknown };

struct VirtualFcStats {
  std::uint64_t requests = 0;
  std::uint64_t error_replies = 0;  // refused or unknown commands
  std::uint64_t simulator_frames = 0;
  std::uint64_t loops = 0;
};

class VirtualFc {
 public:
  VirtualFc(const VirtualFcRuntime& runtime, bool lockstep);

  /// Power-on: the core resets and the clock starts at zero; saved settings (receiver type,
  /// the ARM range) survive.
  void reboot();
  /// Runs `pilot` on board every `every_loops` FC loops while armed; its sticks replace those
  /// that arrive over MSP (AUX channels still come from there). nullptr removes it.
  void setOnboardPilot(OnboardPilot* pilot, int every_loops);
  /// Forgets the ARM mode range, as on a board fresh from the configurator: the FC cannot arm
  /// until one is set over MSP (MSP_SET_MODE_RANGE, e.g. by --provision).
  void clearArmRange();
  /// Feeds bytes from the host; replies (in the request's framing) go to `reply_to`.
  void receive(std::span<const std::uint8_t> bytes, msp::Transport& reply_to);
  /// One loop at the FC's clock `now_s` (real-time mode).
  void runLoop(double now_s);
  /// The FC's clock in real-time mode; lockstep advances it itself.
  void setClock(double now_s) { now_s_ = now_s; }

  const FlightCore& core() const { return core_; }
  bool hitlActive() const { return hitl_; }
  bool lockstep() const { return lockstep_; }
  double clock() const { return now_s_; }
  const VirtualFcStats& stats() const { return stats_; }
  const msp::DecoderStats& decoderStats() const { return decoder_.stats(); }
  /// Normalised motor outputs as they leave the FC (motor test values while disarmed).
  std::array<double, 4> motorOutputs() const;

 private:
  // The MSP commands it answers, one handler each, in a table sorted by command
  // (virtual_fc.cpp); the handlers live by concern in the virtual_fc_*.cpp files.
  using Handler = MspResult (VirtualFc::*)(const msp::FrameView& request, msp::Writer& reply);
  struct HandlerEntry {
    std::uint16_t cmd;
    Handler handle;
  };
  static std::span<const HandlerEntry> handlers();
  MspResult handle(const msp::FrameView& request, msp::Writer& reply);

  // who it is (virtual_fc_identity.cpp)
  MspResult apiVersion(const msp::FrameView& request, msp::Writer& reply);
  MspResult fcVariant(const msp::FrameView& request, msp::Writer& reply);
  MspResult fcVersion(const msp::FrameView& request, msp::Writer& reply);
  MspResult boardInfo(const msp::FrameView& request, msp::Writer& reply);
  MspResult buildInfo(const msp::FrameView& request, msp::Writer& reply);
  // status, modes and arming (virtual_fc_status.cpp)
  MspResult status(const msp::FrameView& request, msp::Writer& reply);
  MspResult statusEx(const msp::FrameView& request, msp::Writer& reply);
  MspResult inavStatus(const msp::FrameView& request, msp::Writer& reply);
  MspResult boxIds(const msp::FrameView& request, msp::Writer& reply);
  MspResult boxNames(const msp::FrameView& request, msp::Writer& reply);
  MspResult modeRanges(const msp::FrameView& request, msp::Writer& reply);
  MspResult setModeRange(const msp::FrameView& request, msp::Writer& reply);
  MspResult setArmingDisabled(const msp::FrameView& request, msp::Writer& reply);
  // settings and the board's configuration (virtual_fc_settings.cpp)
  MspResult motorMixer(const msp::FrameView& request, msp::Writer& reply);
  MspResult inavMixer(const msp::FrameView& request, msp::Writer& reply);
  MspResult rxMap(const msp::FrameView& request, msp::Writer& reply);
  MspResult featureConfig(const msp::FrameView& request, msp::Writer& reply);
  MspResult commonSetting(const msp::FrameView& request, msp::Writer& reply);
  MspResult commonSetSetting(const msp::FrameView& request, msp::Writer& reply);
  MspResult rebootRequest(const msp::FrameView& request, msp::Writer& reply);
  MspResult acknowledge(const msp::FrameView& request, msp::Writer& reply);
  // sticks, motors and sensors (virtual_fc_io.cpp)
  MspResult rc(const msp::FrameView& request, msp::Writer& reply);
  MspResult setRawRc(const msp::FrameView& request, msp::Writer& reply);
  MspResult motor(const msp::FrameView& request, msp::Writer& reply);
  MspResult setMotor(const msp::FrameView& request, msp::Writer& reply);
  MspResult rawImu(const msp::FrameView& request, msp::Writer& reply);
  MspResult attitude(const msp::FrameView& request, msp::Writer& reply);
  MspResult altitude(const msp::FrameView& request, msp::Writer& reply);
  // INAV's HITL (virtual_fc_hitl.cpp)
  MspResult simulator(const msp::FrameView& request, msp::Writer& reply);

  void reply(const msp::FrameView& request, MspResult result, std::span<const std::uint8_t> payload,
             msp::Transport& reply_to);
  msp::StatusFields statusFields() const;
  void runOnboard(const msp::SimulatorRequest& req);
  void applyOnboardSticks();
  std::uint32_t inavArmingFlags() const;

  const VirtualFcRuntime& rt_;
  const bool lockstep_;
  FlightCore core_;
  msp::Decoder decoder_;
  double now_s_ = 0;
  bool hitl_ = false;
  bool reboot_pending_ = false;
  double baro_pa_ = sim::isa::kSeaLevelPa;
  std::uint8_t receiver_type_ =
      msp::kInavReceiverMsp;  // INAV's receiver_type; RC over MSP only if MSP
  OnboardPilot* onboard_ = nullptr;
  int onboard_every_ = 1, onboard_count_ = 0;
  bool onboard_was_armed_ = false;
  sim::Vec3 onboard_integral_ = sim::Vec3::Zero();  // target_integral_body, as the glue keeps it
  std::array<std::uint16_t, 8> host_rc_ = kSafeRcFrameUs;
  std::array<std::int16_t, 4> onboard_rc_{1000, 1500, 1500, 1500};  // throttle, yaw, pitch, roll
  int arm_min_us_, arm_max_us_;  // the saved ARM range on AUX1; min >= max: none
  std::array<std::uint16_t, 4> motor_test_us_{1000, 1000, 1000, 1000};
  VirtualFcStats stats_{};
  std::array<std::uint8_t, 512> payload_{};
  // the estimate in INAV's units, converted once per attitude update
  const std::array<std::int16_t, 3>& attitudeDecideg();
  std::array<std::int16_t, 3> attitude_decideg_{};
  std::uint64_t attitude_decideg_of_ = ~std::uint64_t{0};
  std::array<std::uint8_t, 600> frame_{};
};

}  // namespace hil
