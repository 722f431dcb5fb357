// Rotor vibration on the IMU: the amplitudes, harmonics and speed scaling of the model, and the
// peak a hovering quad's gyro shows at its rotors' turn rate.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "neatpilot/sim/sensors/vibration.hpp"
#include "neatpilot/sim/simulator.hpp"
#include "neatpilot/sim/units.hpp"
#include "sim_fixtures.hpp"

namespace {

using sim::Vec3;

sim::AirframeModel vibratingX500(double acc_mps2, double gyro_dps, double blade_pass_ratio) {
  auto spec = simtest::x500Spec();
  spec.vibration.acc_mps2 = acc_mps2;
  spec.vibration.gyro_dps = gyro_dps;
  spec.vibration.blade_pass_ratio = blade_pass_ratio;
  return sim::compileAirframe(spec, 0.001);
}

// the largest reading over one turn of rotor 0, the only one spinning
Vec3 peakOverOneTurn(const sim::AirframeModel& m, double speed_radps, bool gyro) {
  sim::VibrationState state;
  Vec3 peak(0, 0, 0);
  for (int k = 0; k < 3600; ++k) {
    state.phase_rad[0] = 2.0 * sim::kPi * k / 3600.0;
    const auto v = sim::vibrationAt(m, {speed_radps, 0, 0, 0}, state);
    const Vec3 r = gyro ? v.rates_radps : v.specific_force_mps2;
    peak = peak.cwiseMax(r.cwiseAbs());
  }
  return peak;
}

TEST(Vibration, OneRotorShakesWithItsAmplitudesGrowingWithSpeedSquared) {
  const auto m = vibratingX500(2.0, 5.0, 0.5);
  const Vec3 full = peakOverOneTurn(m, m.spec.max_rotor_speed_radps, false);
  // once per turn in the rotor plane, twice per turn along the shaft at half the amplitude
  EXPECT_NEAR(full.x(), 2.0, 1e-6);
  EXPECT_NEAR(full.y(), 2.0, 1e-6);
  EXPECT_NEAR(full.z(), 1.0, 1e-6);
  const Vec3 half = peakOverOneTurn(m, 0.5 * m.spec.max_rotor_speed_radps, false);
  EXPECT_NEAR(half.x(), 0.5, 1e-6);
  EXPECT_NEAR(half.z(), 0.25, 1e-6);
  // yaw: the in-plane force across the arm, the gyro's amplitude
  const Vec3 g = peakOverOneTurn(m, m.spec.max_rotor_speed_radps, true);
  EXPECT_NEAR(g.z(), 5.0 * sim::kDegToRad, 1e-6);
  // roll and pitch: both harmonics at the arm, 45 degrees off each body axis
  double axial = 0;
  for (int k = 0; k < 3600; ++k) {
    const double p = 2.0 * sim::kPi * k / 3600.0;
    axial = std::max(axial, std::abs(std::sin(p) + 0.5 * std::sin(2.0 * p)));
  }
  EXPECT_NEAR(g.x(), 5.0 * sim::kDegToRad * axial * std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(g.y(), g.x(), 1e-9);
}

TEST(Vibration, OffAddsNothing) {
  const auto m = vibratingX500(0, 0, 0.5);
  sim::VibrationState state;
  sim::initVibration(state);
  const auto v = sim::vibrationAt(m, {1000, 1000, 1000, 1000}, state);
  EXPECT_EQ(v.specific_force_mps2.norm(), 0.0);
  EXPECT_EQ(v.rates_radps.norm(), 0.0);
}

// amplitude of x's component at hz (least squares over many whole-ish periods)
double amplitudeAt(const std::vector<double>& x, double rate_hz, double hz) {
  std::complex<double> sum = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sum += x[k] * std::polar(1.0, -2.0 * sim::kPi * hz * static_cast<double>(k) / rate_hz);
  }
  return 2.0 * std::abs(sum) / static_cast<double>(x.size());
}

// A hover holds every rotor at one speed: the gyro's roll reading then carries the rotors' turn
// rate and its double at the amplitudes the four rotors' phases sum to, and nothing between.
TEST(Vibration, AHoveringQuadsGyroPeaksAtItsRotorsTurnRate) {
  const double gyro_dps = 3.0, ratio = 0.5;
  const auto m = vibratingX500(0.5, gyro_dps, ratio);
  const auto env = simtest::quietEnvironment();  // the simulator keeps a reference
  sim::Simulator s(m, env);
  s.reset(sim::hoverPose(m, {0, 0, 5}), 1);
  std::vector<double> roll, acc_z;
  for (int k = 0; k < 4000; ++k) {
    s.step(simtest::allMotors(m.hover_command));
    roll.push_back(s.state().imu.sample.gyro_radps.x());
    acc_z.push_back(s.state().imu.sample.specific_force_mps2.z() - sim::kStandardGravity);
  }
  const double omega = m.hover_rotor_speed_radps;
  const double turn_hz = omega / (2.0 * sim::kPi);
  sim::VibrationState start;
  sim::initVibration(start);
  const double q = omega / m.spec.max_rotor_speed_radps;
  std::complex<double> once = 0, twice = 0;
  for (int i = 0; i < sim::kMotorCount; ++i) {
    const double arm_y = m.rotor_position_m[i].y() /
                         std::hypot(m.rotor_position_m[i].x(), m.rotor_position_m[i].y());
    once += arm_y * std::polar(1.0, start.phase_rad[i]);
    twice += arm_y * ratio * std::polar(1.0, 2.0 * start.phase_rad[i]);
  }
  const double g = gyro_dps * sim::kDegToRad * q * q;
  EXPECT_NEAR(amplitudeAt(roll, 1000, turn_hz), g * std::abs(once), 0.02 * g * std::abs(once));
  EXPECT_NEAR(amplitudeAt(roll, 1000, 2 * turn_hz), g * std::abs(twice),
              0.02 * g * std::abs(twice));
  EXPECT_LT(amplitudeAt(roll, 1000, 0.7 * turn_hz), 0.02 * g * std::abs(once));
  EXPECT_LT(amplitudeAt(roll, 1000, 1.5 * turn_hz), 0.02 * g * std::abs(once));
  // the accelerometer's shaft axis: twice per turn only
  EXPECT_GT(amplitudeAt(acc_z, 1000, 2 * turn_hz), 0.01);
  EXPECT_LT(amplitudeAt(acc_z, 1000, turn_hz), 0.02 * amplitudeAt(acc_z, 1000, 2 * turn_hz));
  // the body itself does not shake
  EXPECT_NEAR(s.state().angular_velocity_radps.norm(), 0, 1e-9);
}

}  // namespace
