// The pure pieces of the virtual FC's control loop, each a function of its inputs (Betaflight's
// rc.c, pid.c and mixer.c semantics, written for neatpilot).
#pragma once

#include <array>

#include "neatpilot/hil/fc/fc_config.hpp"
#include "neatpilot/sim/frames.hpp"

namespace hil {

/// Stick deflection in [-1, 1] from a channel in microseconds (centre 1500, 500 us each way).
double stickDeflection(double channel_us);

/// Betaflight "actual" rates curve: deg/s for a deflection in [-1, 1].
double actualRate(const AxisRates& r, double deflection);
/// The deflection in [-1, 1] that gives `rate_dps` (clamped to the curve's range): closed form
/// without expo, bisection with it.
double deflectionForRate(const AxisRates& r, double rate_dps);

/// INAV's rc expo (rcLookup) on a deflection in [-1, 1]: x (1 - e + e x^2), e = expo / 100.
double inavExpo(double x, double expo);
/// Angle mode's tilt target in degrees for a roll (0) or pitch (1) deflection: Betaflight's
/// rate curve as a share of its full-stick rate, or INAV's expo curve (fc.model = inav), times
/// the angle limit.
double angleTargetDeg(const VirtualFcConfig& c, std::size_t axis, double deflection);
/// The deflection whose tilt target is `angle_deg` (clamped to the limit).
double deflectionForAngle(const VirtualFcConfig& c, std::size_t axis, double angle_deg);

/// Acro mode's rate in deg/s for a deflection on `axis` (0 roll, 1 pitch, 2 yaw): Betaflight's
/// rate curve, or under fc.model = inav INAV's expo curve times its rate (roll and pitch:
/// inav_rc_expo, inav_max_rate_dps; yaw: inav_rc_yaw_expo, inav_yaw_rate_dps, where set).
double acroRateDps(const VirtualFcConfig& c, std::size_t axis, double deflection);
/// The deflection whose acro rate is `rate_dps` (clamped to full stick).
double deflectionForAcroRate(const VirtualFcConfig& c, std::size_t axis, double rate_dps);

/// Throttle in [0, 1] from the throttle channel: (rc - mincheck) / (2000 - mincheck).
double throttleFromRc(double channel_us, int mincheck_us);

/// PT1 low-pass coefficient for a cutoff at a loop period.
double pt1Alpha(double cutoff_hz, double dt_s);
/// Coefficient of each of a PT2's two PT1 stages, their cutoff raised (by 1.5538) so that the
/// cascade is 3 dB down at `cutoff_hz`, as Betaflight's pt2FilterGain does.
double pt2Alpha(double cutoff_hz, double dt_s);
/// Betaflight's dynamic low-pass cutoff: from min_hz at zero throttle to max_hz at full, on a
/// curve that rises faster at low throttle as expo (0..10) grows.
double dynamicLowpassHz(double throttle, double min_hz, double max_hz, double expo);
/// Coefficient of each of a PT3's three PT1 stages, their cutoff raised (by 1 / sqrt(2^(1/3) - 1))
/// so that the cascade is 3 dB down at `cutoff_hz` (for loop rates far above it), as
/// Betaflight's pt3FilterGain does.
double pt3Alpha(double cutoff_hz, double dt_s);

/// atan2 from a polynomial on the first octant, as flight firmware computes its attitude angles
/// (Betaflight's atan2_approx): within 3e-7 rad of std::atan2 at a fraction of its cost.
double atan2Approx(double y, double x);
/// The FC's Euler angles of its estimate, by atan2Approx (truth uses sim::eulerFromQuat).
sim::EulerZyx eulerFromQuatApprox(const sim::Quat& q_body_to_world);

/// Mixer inputs: roll, pitch, yaw PID sums over 1000 (Betaflight's PID_MIXER_SCALING), FLU axes.
struct MixerInput {
  double roll = 0, pitch = 0, yaw = 0;
  double throttle = 0;  // 0..1
};

/// Quad X in Betaflight order (1 rear-right, 2 front-right, 3 rear-left, 4 front-left).
/// The mix is normalised when its range exceeds 1; without airmode its authority shrinks from
/// 1 at half throttle to 0.5 at zero; the throttle is then shifted so the mix fits in [0, 1].
/// Returns normalised motor outputs: idle + (1 - idle) * (throttle + mix).
std::array<double, 4> mixQuadX(const MixerInput& in, double idle, bool airmode);

}  // namespace hil
