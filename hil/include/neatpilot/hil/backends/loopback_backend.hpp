// The in-process loopback as one backend: the virtual FC, the link into it and the INAV HITL
// backend that speaks to it, owned together. start() powers the virtual FC up afresh, so every
// episode meets an FC fresh from power-on whoever flies it: determinism rests on that.
#pragma once

#include "neatpilot/hil/backends/inav_hitl_backend.hpp"
#include "neatpilot/hil/backends/loopback_link.hpp"
#include "neatpilot/hil/fc/fc_config.hpp"
#include "neatpilot/hil/fc/virtual_fc.hpp"

namespace hil {

class LoopbackBackend final : public FcBackend {
 public:
  /// `options` as for any INAV HITL backend; the loopback makes them lockstep at the FC's period,
  /// without round-trip measurement or a stop flag (it never waits).
  LoopbackBackend(const VirtualFcConfig& config, InavHitlOptions options);

  std::string describe() const override { return inav_.describe(); }
  bool lockstep() const override { return true; }
  double periodS() const override { return runtime_.dt_s; }
  /// Reboots the virtual FC, then starts HITL on it.
  void start() override;
  FcOutput exchange(const FcSensors& sensors) override { return inav_.exchange(sensors); }
  void sendRc(std::span<const std::uint16_t> aetr) override { inav_.sendRc(aetr); }
  void stop() noexcept override { inav_.stop(); }
  msp::ClientStats linkStats() const override { return inav_.linkStats(); }
  std::string disarmReason() const override { return inav_.disarmReason(); }
  bool mayRaiseArmSwitch() override { return inav_.mayRaiseArmSwitch(); }
  std::uint64_t missedReplies() const override { return inav_.missedReplies(); }
  std::string armingBlockers() const override { return inav_.armingBlockers(); }
  bool mayDriveRealMotors() const override { return false; }
  const FcLoopDetail* loopDetail() override;
  /// The virtual FC's model and tune, as Betaflight's log header lines.
  FcFirmware firmwareIdentity() const override;

  VirtualFc& fc() { return fc_; }
  const VirtualFc& fc() const { return fc_; }
  const VirtualFcRuntime& runtime() const { return runtime_; }

 private:
  static InavHitlOptions loopbackOptions(InavHitlOptions o, double period_s);

  VirtualFcRuntime runtime_;
  VirtualFc fc_;
  LoopbackLink link_;
  InavHitlBackend inav_;
  FcLoopDetail detail_;
};

}  // namespace hil
