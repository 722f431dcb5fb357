// The reference every evolved pilot is compared with: a classical cascade on ground truth.
// Position error -> desired acceleration -> tilt angles (the FC's angle mode holds them) and a
// thrust ratio -> sticks, inverting the FC's rate curve and throttle map. Heading is held. In
// acro mode the pilot levels the quad itself, as angle mode would: a rate of fc.level_p / 10
// deg/s per degree of tilt error.
#pragma once

#include "neatpilot/hil/fc/fc_config.hpp"
#include "neatpilot/hil/pilots/pilot.hpp"
#include "neatpilot/sim/airframe/airframe.hpp"

namespace hil {

struct BaselineGains {
  double position_p = 1.2;  // (m/s^2) per m
  double velocity_d = 1.8;  // (m/s^2) per m/s
  double position_i = 0.5;  // (m/s^2) per m s: trims out the tilt an IMU bias leaves
  double altitude_p = 3.0;
  double altitude_d = 2.6;
  double altitude_i = 1.0;  // (m/s^2) per m s
  double max_tilt_deg = 25;
  // stick deflection per rad; at 1.0 the heading hold and the FC's yaw loop build a slow
  // oscillation that grows over a minute (seen in 300 s flights)
  double heading_p = 0.3;
};

class BaselinePilot final : public Pilot {
 public:
  /// Needs the FC's config (to invert its stick curves) and the airframe (for hover thrust).
  BaselinePilot(const VirtualFcConfig& fc, const sim::AirframeModel& model,
                BaselineGains gains = {});
  void reset() override;
  Sticks act(const PilotInput& in) override;

 private:
  // the roll (0) or pitch (1) stick for a tilt, through angle mode or, in acro, the pilot's own
  // level loop on the tilt it has
  double stickForTilt(int axis, double angle_deg, double tilt_now_deg) const;
  VirtualFcConfig fc_;
  double hover_command_;
  BaselineGains g_;
  double altitude_integral_ = 0;
  sim::Vec3 position_integral_{0, 0, 0};
  double last_time_s_ = 0;
};

}  // namespace hil
