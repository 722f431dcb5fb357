// Virtual FC configuration (Betaflight units and defaults) and the runtime derived from it,
// as Betaflight derives pidRuntime_t from pidProfile_t: coefficients computed once.
#pragma once

#include <array>

#include "neatpilot/hil/fc/biquad_lowpass.hpp"
#include "neatpilot/hil/fc/inav_attitude_estimator.hpp"

namespace hil {

enum class FlightMode { Angle, Acro };

/// Whose FC the virtual FC flies: Betaflight's (2025.12), or INAV's level loop, stick curve, gyro
/// filters, rate PID and attitude estimate (fc.model = inav; the mixer stays Betaflight's).
enum class FcModel { Betaflight, Inav };

struct AxisPid {
  double p, i, d, f;  // Betaflight's integer gains
};

/// Betaflight "actual" rates: centre sensitivity 10 * rc_rate deg/s, maximum 10 * super_rate.
struct AxisRates {
  double rc_rate = 7;
  double super_rate = 67;
  double expo = 0;  // 0..100
};

struct VirtualFcConfig {
  double loop_hz = 1000;  // PID loop; in lockstep each loop is one MSP_SIMULATOR exchange
  FlightMode mode = FlightMode::Angle;
  FcModel model = FcModel::Betaflight;
  // roll, pitch, yaw (Betaflight 2025.12 defaults; D is D-max's base)
  std::array<AxisPid, 3> pid{{{45, 80, 30, 120}, {47, 84, 34, 125}, {45, 80, 0, 120}}};
  // Betaflight 2025.12's rate loop around the PID. Each part is off at 0, as the virtual FC flew
  // before it modelled them; fc.model = inav leaves them off (it flies INAV's rate loop below).
  // D-max: D rises from pid.d toward d_max on fast gyro changes (gyro share d_max_gain) and, on
  // acro axes, fast setpoint changes (d_max_advance)
  std::array<double, 3> d_max{40, 46, 0};
  double d_max_gain = 37;  // Betaflight master: 0
  double d_max_advance = 20;
  // TPA on D: tpa_rate percent of D taken off from tpa_breakpoint_us to full throttle, and
  // tpa_low_rate percent at zero throttle until the throttle first passes tpa_low_breakpoint_us
  double tpa_rate = 65;
  int tpa_breakpoint_us = 1350;
  double tpa_low_rate = 20;
  int tpa_low_breakpoint_us = 1050;
  // I-term relax (roll, pitch): the I term rests while the setpoint's high-pass at this cutoff
  // nears 40 deg/s (8 in angle mode)
  double iterm_relax_cutoff_hz = 15;
  // anti-gravity: the I term (and P) boosted on fast throttle changes
  double anti_gravity_gain = 80;
  double anti_gravity_cutoff_hz = 5;
  double anti_gravity_p_gain = 100;
  // throttle boost: throttle_boost / 10 of the throttle's high-pass added to it
  double throttle_boost = 5;
  double throttle_boost_cutoff_hz = 15;
  // RC smoothing of the throttle: a PT3 whose cutoff follows the RC rate, as the feedforward's
  bool throttle_smoothing = true;
  // the gyro's and the D term's low-passes (PT1 each); the first of each moves with the
  // throttle from its minimum to dyn_max (0: static), on dyn_lpf_expo's curve
  double gyro_lpf_hz = 250;
  double gyro_lpf_dyn_max_hz = 500;
  double gyro_lpf2_hz = 500;
  double dterm_lpf_dyn_max_hz = 150;
  double dterm_lpf2_hz = 150;
  double dyn_lpf_expo = 5;
  std::array<AxisRates, 3> rates{};
  double angle_limit_deg = 60;
  double level_p = 50;  // angle mode: 5 deg/s of rate per degree of error
  // angle mode's stick feedforward (Betaflight 4.5 and later): level_f / 100 of the stick's
  // angle speed added to the level rate, through a PT3 of angle_feedforward_smoothing_ms;
  // 0 = off, as before 4.5
  double level_f = 50;
  double angle_feedforward_smoothing_ms = 80;
  // the rate PID's F on angle mode's rate output: Betaflight 4.5 and later leave it off
  bool angle_rate_feedforward = false;
  // how the stick's speed is taken from RC frames (Betaflight's feedforward_* defaults)
  double feedforward_smooth_factor = 65;  // percent: PT1 on the speed, normalised to 250 Hz RC
  double feedforward_jitter_factor = 7;   // RC steps below which feedforward is attenuated
  double feedforward_boost = 15;          // tenths: share of the stick's acceleration added
  double rc_smoothing_auto_factor = 30;
  // fc.model = inav: INAV 9's multirotor defaults. The stick's tilt is the limit times rc_expo's
  // curve; the level loop gives inav_level_p / 6.56 deg/s per degree, clamped to 10 times the
  // stabilised rate, through a PT1 at inav_level_lpf_hz (INAV's I of LEVEL)
  double inav_level_p = 20;
  double inav_level_lpf_hz = 15;
  double inav_rc_expo = 70;
  double inav_max_rate_dps = 200;  // feedforward PT3 cutoff = RC rate * 1.5 / (1 + f/10)
  // INAV's yaw stick: rc_yaw_expo's curve times yaw_rate (0: Betaflight's curve, as before)
  double inav_yaw_rate_dps = 200;
  double inav_rc_yaw_expo = 20;
  // INAV's multirotor rate loop (off: Betaflight's PID without the loop around it, as before):
  // P, I, D and CD (INAV's feedforward, mc_cd_*) in INAV's units; the gyro through a PT1 at
  // inav_gyro_anti_alias_hz, one at inav_gyro_lpf_hz and INAV's Kalman (setpoint_kalman_q;
  // 0 = off); D through a PT2 and scaled by D-boost between its min and max.
  // In HITL (inav_hitl_period_ms > 0: a gyro sample every so often) INAV skips the first PT1 and
  // filters the gyro in place every loop (inav_looptime_us), so each sample passes its main PT1
  // once, at the loop's coefficient: a lower cutoff in effect (60 Hz at 2 kHz, a sample every
  // 2 ms: 15 Hz)
  bool inav_rate_loop = true;
  std::array<AxisPid, 3> inav_pid{{{40, 30, 23, 60}, {40, 30, 23, 60}, {85, 45, 0, 60}}};
  double inav_looptime_us = 500;
  double inav_hitl_period_ms = 2;
  double inav_gyro_anti_alias_hz = 250;
  double inav_gyro_lpf_hz = 60;
  double inav_kalman_q = 100;
  double inav_dterm_lpf_hz = 110;
  double inav_d_boost_min = 0.5;
  double inav_d_boost_max = 1.25;
  double pidsum_limit = 500;
  double pidsum_limit_yaw = 400;
  double iterm_limit = 400;
  double dterm_lpf_hz = 75;     // D-term low-pass 1 (its minimum when dynamic)
  double rc_smoothing_hz = 30;  // setpoint smoothing against RC steps
  double motor_idle = 0.055;    // dshot_idle_value 550 = 5.5 %
  bool airmode = false;
  int mincheck_us = 1050;
  int rx_min_us = 885;
  int rx_max_us = 2115;
  double small_angle_deg = 25;
  double calibration_s = 0.2;        // gyro calibration after boot: arming blocked
  double rx_loss_s = 0.15;           // no frame this long: RX loss
  double invalid_hold_s = 0.3;       // invalid channels keep their last value this long
  double failsafe_delay_s = 1.5;     // from RX loss to stage 2 (drop: disarm)
  double failsafe_recovery_s = 0.5;  // valid RC needed this long before arming again
  int arm_min_us = 1700;             // ARM range on AUX1
  int arm_max_us = 2100;
  // the attitude estimate and angle mode's attitude, from the gyro and accelerometer averaged
  // since the last update: Betaflight's ATTITUDE task runs at the accelerometer rate over
  // imu_process_denom (2) in angle mode, about 500 Hz
  double attitude_hz = 500;
  double level_lpf_hz = 50;    // PT3 on angle mode's rate output (Betaflight's ATTITUDE_CUTOFF_HZ)
  double estimator_kp = 0.25;  // Mahony gain armed (Betaflight imu_dcm_kp 2500)
  double estimator_kp_disarmed = 2.5;
  // fc.model = inav: INAV's attitude estimate in place of Betaflight's (off: Betaflight's, as
  // before), with INAV's ahrs_* settings in its units
  bool inav_estimator = true;
  double inav_ahrs_dcm_kp = 2000;
  double inav_ahrs_dcm_ki = 50;
  double inav_ahrs_acc_ignore_rate_dps = 15;
  double inav_ahrs_acc_ignore_slope_dps = 5;
};

struct AxisCoefficients {
  double kp, ki, kd, kf;
};

/// INAV's per-axis coefficients: P, I, D and CD per deg/s (CD per deg/s of the rate target's
/// change per second), and the back-calculation gain that unwinds I when the sum is clamped.
struct InavAxisCoefficients {
  double kp = 0, ki = 0, kd = 0, kcd = 0, kt = 0;
};

struct VirtualFcRuntime {
  VirtualFcConfig config;
  double dt_s = 0.001;
  std::array<AxisCoefficients, 3> pid{};
  double dterm_alpha = 1;  // D-term low-pass 1 at its static (or minimum) cutoff
  double dterm_lpf2_alpha = 1;
  double gyro_alpha = 1;  // gyro low-pass 1 at its static (or minimum) cutoff
  double gyro_lpf2_alpha = 1;
  std::array<double, 3> d_max_ratio{1, 1, 1};  // D-max over D; 1: no boost
  double d_max_gyro_gain = 0;
  double d_max_setpoint_gain = 0;
  double d_max_range_alpha = 1;    // each PT2 stage on the D's input to the boost
  double d_max_lowpass_alpha = 1;  // each PT2 stage on the boost
  double tpa_breakpoint = 1;       // throttle 0..1
  double tpa_multiplier = 0;
  double tpa_low_breakpoint = 0;
  double tpa_low_multiplier = 0;
  double relax_alpha = 0;         // the I-term relax's PT1; 0: relax off
  double anti_gravity_alpha = 1;  // each PT2 stage on the throttle's speed
  double anti_gravity_p_gain = 0;
  double throttle_boost = 0;
  double throttle_boost_alpha = 1;
  double rc_smooth_alpha = 1;
  std::array<double, 3> full_rate_dps{};  // each axis's rate at full stick
  double level_gain = 5;                  // deg/s per degree
  int attitude_every = 2;                 // loops per attitude update
  bool inav_estimator = false;            // fc.model = inav with fc.inav_estimator
  InavEstimatorGains inav_estimator_gains;
  double level_alpha = 1;                       // each PT3 stage on angle mode's rate output
  double angle_feedforward_alpha = 1;           // each PT3 stage on angle mode's stick feedforward
  double feedforward_smoothing_tau_s = 0;       // the stick speed's PT1, as a delay
  double feedforward_rc_cutoff_factor = 0.375;  // of the RC rate: the feedforward's PT3 cutoff
  double inav_level_gain = 20 / 6.56;           // deg/s per degree (FP_PID_LEVEL_P_MULTIPLIER)
  double inav_level_alpha = 1;                  // the PT1 on INAV's level rate
  double small_angle_cos = 0;                   // cos(small_angle_deg): the arming tilt test
  // fc.model = inav with inav_rate_loop: INAV's gyro filters and rate PID
  bool inav_rate_loop = false;
  std::array<InavAxisCoefficients, 3> inav_pid{};
  double inav_gyro_anti_alias_alpha = 1;
  double inav_gyro_alpha = 1;
  double inav_kalman_q = 0;              // INAV's q times its 0.03; 0: no Kalman
  double inav_dterm_alpha = 1;           // each PT2 stage on D's gyro difference
  double inav_cd_alpha = 1;              // each PT3 stage on the rate target's change
  double inav_relax_alpha = 1;           // I-term relax's PT1 (roll, pitch)
  double inav_d_boost_alpha = 1;         // the PT1 on the boost
  BiquadCoefficients inav_d_boost_gyro;  // the biquad on the gyro's acceleration D-boost reads
  double inav_d_boost_target_acceleration = 2000;  // deg/s^2 of rate target at full boost down
};

/// Throws std::invalid_argument on a config Betaflight would not accept.
VirtualFcRuntime compileFcConfig(const VirtualFcConfig& config);

}  // namespace hil
