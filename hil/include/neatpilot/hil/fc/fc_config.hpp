// Virtual FC configuration (Betaflight units and defaults) and the runtime derived from it,
// as Betaflight derives pidRuntime_t from pidProfile_t: coefficients computed once.
#pragma once

#include <array>

namespace hil {

enum class FlightMode { Angle, Acro };

/// Whose angle mode the virtual FC flies: Betaflight's (4.5 on), or INAV's level loop and stick
/// curve (fc.model = inav; the rate loop, estimator and mixer stay Betaflight's so far).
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
  // roll, pitch, yaw (Betaflight 4.5 defaults)
  std::array<AxisPid, 3> pid{{{45, 80, 40, 120}, {47, 84, 46, 125}, {45, 80, 0, 120}}};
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
  double pidsum_limit = 500;
  double pidsum_limit_yaw = 400;
  double iterm_limit = 400;
  double dterm_lpf_hz = 100;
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
};

struct AxisCoefficients {
  double kp, ki, kd, kf;
};

struct VirtualFcRuntime {
  VirtualFcConfig config;
  double dt_s = 0.001;
  std::array<AxisCoefficients, 3> pid{};
  double dterm_alpha = 1;  // PT1 coefficient at the loop rate
  double rc_smooth_alpha = 1;
  std::array<double, 3> full_rate_dps{};        // each axis's rate at full stick
  double level_gain = 5;                        // deg/s per degree
  int attitude_every = 2;                       // loops per attitude update
  double level_alpha = 1;                       // each PT3 stage on angle mode's rate output
  double angle_feedforward_alpha = 1;           // each PT3 stage on angle mode's stick feedforward
  double feedforward_smoothing_tau_s = 0;       // the stick speed's PT1, as a delay
  double feedforward_rc_cutoff_factor = 0.375;  // of the RC rate: the feedforward's PT3 cutoff
  double inav_level_gain = 20 / 6.56;           // deg/s per degree (FP_PID_LEVEL_P_MULTIPLIER)
  double inav_level_alpha = 1;                  // the PT1 on INAV's level rate
  double small_angle_cos = 0;                   // cos(small_angle_deg): the arming tilt test
};

/// Throws std::invalid_argument on a config Betaflight would not accept.
VirtualFcRuntime compileFcConfig(const VirtualFcConfig& config);

}  // namespace hil
