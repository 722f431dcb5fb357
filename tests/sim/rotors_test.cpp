#include <gtest/gtest.h>

#include "neatpilot/sim/airframe/rotors.hpp"
#include "sim_fixtures.hpp"

namespace {

const sim::AirframeModel& model() {
  static const auto m = sim::compileAirframe(simtest::x500Spec(), 0.001);
  return m;
}

// Betaflight's mixerQuadX, per motor: roll, pitch, yaw columns. Its yaw PID is negated before the
// mixer (yaw_motors_reversed off), so speeding up motor i yaws the body by -yaw[i].
struct MixerRow {
  double roll, pitch, yaw;
};
constexpr MixerRow kQuadX[4] = {{-1, 1, -1}, {-1, -1, 1}, {1, 1, 1}, {1, -1, -1}};

TEST(Rotors, EachMotorTurnsTheBodyTheWayTheBetaflightMixerExpects) {
  for (int i = 0; i < 4; ++i) {
    std::array<double, 4> speed{};
    speed.fill(model().hover_rotor_speed_radps);
    const auto base = sim::rotorWrench(model(), speed, sim::Vec3::Zero());
    speed[static_cast<std::size_t>(i)] *= 1.05;
    const auto more = sim::rotorWrench(model(), speed, sim::Vec3::Zero());
    const sim::Vec3 d = more.torque_nm - base.torque_nm;
    // Betaflight's body axes are FLU: roll right = +x, pitch nose down = +y, yaw left = +z
    const auto& row = kQuadX[i];
    EXPECT_GT(d.x() * row.roll, 0) << "motor " << i + 1 << " roll";
    EXPECT_GT(d.y() * row.pitch, 0) << "motor " << i + 1 << " pitch";
    EXPECT_GT(-d.z() * row.yaw, 0) << "motor " << i + 1 << " yaw";
    EXPECT_GT(more.force_n.z(), base.force_n.z());
  }
}

TEST(Rotors, BalancedHoverHasNoTorque) {
  std::array<double, 4> speed{};
  speed.fill(model().hover_rotor_speed_radps);
  const auto w = sim::rotorWrench(model(), speed, sim::Vec3::Zero());
  EXPECT_NEAR(w.force_n.z(), model().weight_n, 1e-9);
  EXPECT_NEAR(w.torque_nm.norm(), 0, 1e-12);
}

TEST(Rotors, AsymmetricLag) {
  std::array<double, 4> speed{};
  sim::advanceRotors(model(), simtest::allMotors(1.0), 1.0, speed);
  EXPECT_NEAR(speed[0], 1000 * model().lag_alpha_up, 1e-9);
  // 63 % of a step after one time constant, speeding up
  speed.fill(0);
  for (int k = 0; k < 125; ++k) sim::advanceRotors(model(), simtest::allMotors(0.5), 1.0, speed);
  EXPECT_NEAR(speed[0] / 500.0, 1 - std::exp(-10.0), 1e-9);
  // slowing down takes twice as long for the x500 (25 ms against 12.5 ms)
  speed.fill(1000);
  for (int k = 0; k < 25; ++k) sim::advanceRotors(model(), simtest::allMotors(0.0), 1.0, speed);
  EXPECT_NEAR(speed[0] / 1000.0, std::exp(-1.0), 1e-9);
}

TEST(Rotors, CommandIsClampedAndScaledByVoltage) {
  EXPECT_DOUBLE_EQ(sim::commandedRotorSpeed(model(), 1.7, 1.0), 1000);
  EXPECT_DOUBLE_EQ(sim::commandedRotorSpeed(model(), -0.2, 1.0), 0);
  EXPECT_DOUBLE_EQ(sim::commandedRotorSpeed(model(), 0.5, 0.9), 450);
}

TEST(Rotors, DragOpposesAirflow) {
  auto spec = simtest::x500Spec();
  spec.rotor_drag_coefficient = 8.06428e-5;
  spec.body_drag_coefficient = {0.1, 0.1, 0.2};
  const auto m = sim::compileAirframe(spec, 0.001);
  std::array<double, 4> speed{};
  speed.fill(m.hover_rotor_speed_radps);
  const sim::Vec3 v(3, -2, 0);
  const auto w = sim::rotorWrench(m, speed, v);
  EXPECT_LT(w.force_n.x(), 0);
  EXPECT_GT(w.force_n.y(), 0);
  EXPECT_NEAR(w.force_n.x(), -4 * 8.06428e-5 * m.hover_rotor_speed_radps * 3, 1e-9);
  const auto d = sim::bodyDrag(m, sim::Vec3(2, -1, -3));
  EXPECT_DOUBLE_EQ(d.x(), -0.4);
  EXPECT_DOUBLE_EQ(d.y(), 0.1);
  EXPECT_DOUBLE_EQ(d.z(), 1.8);
}

}  // namespace
