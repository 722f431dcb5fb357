#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "neatpilot/sim/decimator.hpp"
#include "neatpilot/sim/simulator.hpp"
#include "sim_fixtures.hpp"

namespace {

using sim::Vec3;
using simtest::allMotors;

class Physics : public ::testing::Test {
 protected:
  sim::AirframeModel model = sim::compileAirframe(simtest::x500Spec(), 0.001);
  sim::EnvironmentSpec env = simtest::quietEnvironment();
};

TEST_F(Physics, FreeFallFollowsGravityAndTheAccelerometerReadsZero) {
  sim::Simulator s(model, env);
  sim::InitialPose p;
  p.position_m = {0, 0, 50};
  s.reset(p, 1);
  for (int k = 0; k < 2000; ++k) s.step(allMotors(0));
  const double t = 2.0;
  // ODE's semi-implicit Euler is first order: error ~ g t dt / 2
  EXPECT_NEAR(s.state().position_m.z(), 50 - 0.5 * sim::kStandardGravity * t * t, 0.011);
  EXPECT_NEAR(s.state().velocity_mps.z(), -sim::kStandardGravity * t, 1e-9);
  EXPECT_NEAR(s.state().imu.sample.specific_force_mps2.norm(), 0, 1e-9);
}

TEST_F(Physics, HoverAtTheAnalyticRotorSpeedHoldsStill) {
  sim::Simulator s(model, env);
  s.reset(sim::hoverPose(model, {1, 2, 5}), 1);
  for (int k = 0; k < 5000; ++k) s.step(allMotors(model.hover_command));
  EXPECT_NEAR(s.state().position_m.z(), 5, 1e-6);
  EXPECT_NEAR(s.state().velocity_mps.norm(), 0, 1e-6);
  EXPECT_NEAR(s.state().angular_velocity_radps.norm(), 0, 1e-9);
  const Vec3 f = s.state().imu.sample.specific_force_mps2;
  EXPECT_NEAR(f.x(), 0, 1e-6);
  EXPECT_NEAR(f.y(), 0, 1e-6);
  EXPECT_NEAR(f.z(), sim::kStandardGravity, 1e-6);
  EXPECT_FALSE(s.state().events.on_ground);
}

TEST_F(Physics, AccelerometerAtRestOnTheGroundReadsPlusOneG) {
  sim::Simulator s(model, env);
  sim::InitialPose p;
  p.position_m = {0, 0, 0.1};  // half the collision box height: resting
  s.reset(p, 1);
  for (int k = 0; k < 1000; ++k) s.step(allMotors(0));
  const Vec3 f = s.state().imu.sample.specific_force_mps2;
  EXPECT_NEAR(f.z(), sim::kStandardGravity, 0.05);
  EXPECT_NEAR(std::hypot(f.x(), f.y()), 0, 0.05);
  EXPECT_TRUE(s.state().events.on_ground);
  EXPECT_NEAR(s.state().position_m.z(), 0.1, 0.01);
}

TEST_F(Physics, SpecificForceMatchesThrustOverMassInFreeFlight) {
  sim::Simulator s(model, env);
  s.reset(sim::hoverPose(model, {0, 0, 20}), 1);
  for (int k = 0; k < 300; ++k) s.step(allMotors(0.8));
  const auto& st = s.state();
  double thrust = 0;
  for (double w : st.rotor_speed_radps) thrust += model.spec.thrust_coefficient * w * w;
  EXPECT_NEAR(st.imu.sample.specific_force_mps2.z(), thrust / model.spec.mass_kg, 1e-6);
  EXPECT_GT(st.velocity_mps.z(), 0);
}

TEST_F(Physics, GyroReadsAKnownSpin) {
  sim::Simulator s(model, env);
  sim::InitialPose p;
  p.position_m = {0, 0, 50};
  p.angular_velocity_radps = {0, 0, 1.5};  // yawing left, about the major axis
  s.reset(p, 1);
  for (int k = 0; k < 500; ++k) s.step(allMotors(0));
  EXPECT_NEAR(s.state().imu.sample.gyro_radps.z(), 1.5, 1e-9);
  EXPECT_NEAR(s.state().imu.sample.gyro_radps.head<2>().norm(), 0, 1e-9);
  // rates are body rates: a roll spin reads on body x whichever way the quad faces
  p.attitude = sim::quatFromEuler({0, 0, 1.2});
  p.angular_velocity_radps = {0.7, 0, 0};
  s.reset(p, 1);
  for (int k = 0; k < 100; ++k) s.step(allMotors(0));
  EXPECT_NEAR(s.state().imu.sample.gyro_radps.x(), 0.7, 1e-6);
  EXPECT_NEAR(s.state().imu.sample.gyro_radps.y(), 0, 1e-6);
}

TEST_F(Physics, EachMotorAloneRollsPitchesAndYawsWithBetaflightsSigns) {
  // roll, pitch and yaw column signs of Betaflight's Quad X mixer (yaw as it reaches the motors)
  const double expect[4][3] = {{-1, 1, 1}, {-1, -1, -1}, {1, 1, -1}, {1, -1, 1}};
  for (int i = 0; i < 4; ++i) {
    sim::Simulator s(model, env);
    s.reset(sim::hoverPose(model, {0, 0, 10}), 1);
    auto cmd = allMotors(model.hover_command);
    cmd[static_cast<std::size_t>(i)] += 0.05;
    for (int k = 0; k < 50; ++k) s.step(cmd);
    const Vec3 w = s.state().angular_velocity_radps;
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_GT(w[axis] * expect[i][axis], 1e-3) << "motor " << i + 1 << " axis " << axis;
    }
  }
}

TEST_F(Physics, WindPushesTheBodyDownwind) {
  auto spec = simtest::x500Spec();
  spec.body_drag_coefficient = {0.15, 0.15, 0.3};
  const auto m = sim::compileAirframe(spec, 0.001);
  env.wind.mean_mps = {5, 0, 0};
  sim::Simulator s(m, env);
  s.reset(sim::hoverPose(m, {0, 0, 10}), 1);
  for (int k = 0; k < 2000; ++k) s.step(allMotors(m.hover_command));
  EXPECT_GT(s.state().velocity_mps.x(), 0.5);
  EXPECT_GT(s.state().position_m.x(), 0.3);
  EXPECT_NEAR(s.state().position_m.y(), 0, 1e-6);
}

TEST_F(Physics, TouchdownAndBoundaryAreEventsNotStops) {
  env.bounds.min_m = {-1, -1, -1};
  env.bounds.max_m = {1, 1, 5};
  sim::Simulator s(model, env);
  sim::InitialPose p;
  p.position_m = {0, 0, 1.0};
  p.velocity_mps = {3, 0, 0};
  s.reset(p, 1);
  for (int k = 0; k < 1500; ++k) s.step(allMotors(0));
  const auto& e = s.state().events;
  EXPECT_EQ(e.ground_touchdowns, 1u);
  // fell 0.9 m: touchdown at about sqrt(2 g h)
  EXPECT_NEAR(e.max_impact_speed_mps, std::sqrt(2 * sim::kStandardGravity * 0.9), 0.1);
  EXPECT_EQ(e.boundary_exits, 1u);
  EXPECT_TRUE(e.out_of_bounds);
  EXPECT_NEAR(s.state().time_s, 1.5, 1e-12);
  EXPECT_GT(s.state().position_m.x(), 1);
}

TEST_F(Physics, NonFiniteCommandDivergesWithoutThrowing) {
  sim::Simulator s(model, env);
  s.reset(sim::hoverPose(model, {0, 0, 10}), 1);
  for (int k = 0; k < 10; ++k) s.step(allMotors(model.hover_command));
  const Vec3 before = s.state().position_m;
  s.step(allMotors(std::nan("")));
  EXPECT_TRUE(s.state().diverged);
  EXPECT_EQ(s.state().position_m, before);  // frozen at the last finite state
  s.step(allMotors(model.hover_command));
  EXPECT_TRUE(s.state().diverged);
}

TEST_F(Physics, BatterySagsUnderLoad) {
  auto spec = simtest::x500Spec();
  spec.battery.enabled = true;
  spec.battery.cells = 4;
  spec.battery.capacity_ah = 5.0;
  spec.battery.internal_resistance_ohm = 0.05;
  const auto m = sim::compileAirframe(spec, 0.001);
  sim::Simulator s(m, env);
  s.reset(sim::hoverPose(m, {0, 0, 50}), 1);
  EXPECT_NEAR(s.state().battery.voltage_v, 16.8, 1e-9);
  for (int k = 0; k < 200; ++k) s.step(allMotors(1.0));
  const auto& b = s.state().battery;
  EXPECT_GT(b.current_a, 20);
  EXPECT_LT(b.voltage_v, 16.8 - 20 * 0.05 * 0.9);
  EXPECT_LT(b.state_of_charge, 1.0);
  // a lower voltage means slower rotors than the same command at full voltage
  EXPECT_LT(s.state().rotor_speed_radps[0], 1000 * (1 - std::exp(-0.2 / 0.0125)) * 0.99);
}

std::vector<double> trajectory(const sim::AirframeModel& m, const sim::EnvironmentSpec& e,
                               std::uint64_t seed) {
  sim::Simulator s(m, e);
  s.reset(sim::hoverPose(m, {0, 0, 10}), seed);
  std::vector<double> out;
  for (int k = 0; k < 3000; ++k) {
    const double wobble = 0.03 * std::sin(k * 0.01);
    s.step({m.hover_command + wobble, m.hover_command - wobble, m.hover_command, m.hover_command});
    const auto& st = s.state();
    for (double v :
         {st.position_m.x(), st.position_m.y(), st.position_m.z(), st.attitude.w(), st.attitude.x(),
          st.imu.sample.gyro_radps.x(), st.imu.sample.specific_force_mps2.z(), st.wind_mps.x()}) {
      out.push_back(v);
    }
  }
  return out;
}

sim::EnvironmentSpec noisyEnvironment() {
  auto e = simtest::quietEnvironment();
  e.imu.gyro_noise_density = 0.0003394;
  e.imu.gyro_random_walk = 3.8785e-5;
  e.imu.gyro_bias_sigma = 0.0087;
  e.imu.acc_noise_density = 0.004;
  e.imu.acc_random_walk = 0.006;
  e.imu.acc_bias_sigma = 0.196;
  e.wind.mean_mps = {1, 0, 0};
  e.wind.gust_sigma_mps = 1.5;
  e.wind.gust_tau_s = 1.0;
  return e;
}

// the x500 with body drag, at 1 kHz
sim::AirframeModel draggyX500() {
  auto spec = simtest::x500Spec();
  spec.body_drag_coefficient = {0.15, 0.15, 0.3};
  return sim::compileAirframe(spec, 0.001);
}

TEST(Determinism, SameSeedIsBitIdenticalAndSeedsDiffer) {
  const auto m = draggyX500();
  const auto e = noisyEnvironment();
  const auto a = trajectory(m, e, 42);
  const auto b = trajectory(m, e, 42);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
  const auto c = trajectory(m, e, 43);
  EXPECT_NE(std::memcmp(a.data(), c.data(), a.size() * sizeof(double)), 0);
}

TEST(Determinism, TwoSimulatorsOnTwoThreadsMatchASingleThread) {
  const auto m = draggyX500();
  const auto e = noisyEnvironment();
  const auto reference7 = trajectory(m, e, 7);
  const auto reference8 = trajectory(m, e, 8);
  std::vector<double> t7, t8;
  std::thread a([&] { t7 = trajectory(m, e, 7); });
  std::thread b([&] { t8 = trajectory(m, e, 8); });
  a.join();
  b.join();
  EXPECT_EQ(t7, reference7);
  EXPECT_EQ(t8, reference8);
}

}  // namespace

namespace {

// the clocks behind the session's rates and the IMU's: first on tick `first`, then every n-th
TEST(Decimator, FiresOnItsFirstTickThenEveryNth) {
  sim::Decimator from_start(3), later(4, 4);
  std::string a, b;
  for (int i = 0; i < 9; ++i) {
    a += from_start.tick() ? 'x' : '.';
    b += later.tick() ? 'x' : '.';
  }
  EXPECT_EQ(a, "x..x..x..");
  EXPECT_EQ(b, "...x...x.");
}

}  // namespace
