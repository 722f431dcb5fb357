// INAV 9's multirotor rate loop, for fc.model = inav (from INAV's sensors/gyro.c, flight/kalman.c
// and flight/pid.c): the gyro through two PT1s and INAV's Kalman, then P, D on the gyro through a
// PT2 scaled by D-boost, the control derivative (INAV's feedforward) on the rate target's change,
// and I on the relaxed error, unwound by back-calculation when the sum is clamped and bounded to
// a third of it. Not modelled: the dynamic gyro notches (they follow vibration peaks the IMU model
// has none of), the I term's hold while the motors saturate and its windup scaler.
#pragma once

#include <array>
#include <cstddef>

#include "neatpilot/hil/fc/biquad_lowpass.hpp"
#include "neatpilot/hil/fc/fc_config.hpp"

namespace hil {

/// INAV's gyro Kalman on one axis: the spread of the last 64 samples is its measurement noise;
/// its process noise grows with how far its estimate is from the stick's rate.
struct InavKalmanAxis {
  static constexpr std::size_t kWindow = 64;
  std::array<double, kWindow + 1> samples{};     // a ring one longer than the window
  std::array<double, kWindow + 1> deviations{};  // each sample's squared distance from the mean
  std::size_t next = 0;
  double sum = 0, deviation_sum = 0, mean = 0;
  double x = 0, last_x = 0;      // the estimate, deg/s, and the one before
  double p = 30, r = 88, e = 1;  // INAV's seeds
};

struct InavGyroAxis {
  double anti_alias = 0, main = 0;  // the two PT1s, deg/s
  InavKalmanAxis kalman;
};

struct InavRateAxis {
  double iterm = 0;
  double previous_gyro_dps = 0, previous_target_dps = 0;
  std::array<double, 2> dterm_pt2{};
  std::array<double, 3> cd_pt3{};
  double relax_lpf = 0;
  BiquadState d_boost_gyro;
  double d_boost = 1;
  double p = 0, d = 0, cd = 0;  // the last loop's terms (with iterm): what a flight log shows
};

/// One loop's gyro sample on one axis (deg/s) through INAV's filters; `stick_rate_dps` is the
/// rate the sticks ask for (INAV hands its Kalman the rate target before angle mode's).
double inavGyroFilter(const VirtualFcRuntime& rt, InavGyroAxis& g, double gyro_dps,
                      double stick_rate_dps);

/// One axis of INAV's rate PID: the sum in PID units (a thousandth of the motors' range), clamped
/// to `sum_limit`; the I term rests at zero unless `integrate`.
double inavRatePidStep(const VirtualFcRuntime& rt, std::size_t axis, InavRateAxis& s,
                       double target_dps, double gyro_dps, double sum_limit, bool integrate);

}  // namespace hil
