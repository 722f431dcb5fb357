#include <gtest/gtest.h>

#include <cmath>

#include "neatpilot/sim/airframe/airframe.hpp"
#include "sim_fixtures.hpp"

namespace {

TEST(Airframe, DerivedConstantsAreComputed) {
  const auto m = sim::compileAirframe(simtest::x500Spec(), 0.001);
  const double weight = 2.0 * sim::kStandardGravity;
  EXPECT_NEAR(m.weight_n, weight, 1e-12);
  // hover: four rotors carry the weight, T = k w^2
  EXPECT_NEAR(m.hover_rotor_speed_radps, std::sqrt(weight / (4 * 8.54858e-6)), 1e-9);
  EXPECT_NEAR(m.hover_command, m.hover_rotor_speed_radps / 1000.0, 1e-12);
  EXPECT_NEAR(m.thrust_to_weight, 4 * 8.54858e-6 * 1e6 / weight, 1e-12);
  EXPECT_NEAR(m.inertia_inverse.z(), 1 / 0.04, 1e-12);
  EXPECT_NEAR(m.lag_alpha_up, 1 - std::exp(-0.001 / 0.0125), 1e-15);
}

TEST(Airframe, BetaflightQuadXOrderAndSpin) {
  const auto m = sim::compileAirframe(simtest::x500Spec(), 0.001);
  // 1 rear-right, 2 front-right, 3 rear-left, 4 front-left (x forward, y left)
  EXPECT_LT(m.rotor_position_m[0].x(), 0);
  EXPECT_LT(m.rotor_position_m[0].y(), 0);
  EXPECT_GT(m.rotor_position_m[1].x(), 0);
  EXPECT_LT(m.rotor_position_m[1].y(), 0);
  EXPECT_LT(m.rotor_position_m[2].x(), 0);
  EXPECT_GT(m.rotor_position_m[2].y(), 0);
  EXPECT_GT(m.rotor_position_m[3].x(), 0);
  EXPECT_GT(m.rotor_position_m[3].y(), 0);
  // props in: 1 and 4 clockwise, 2 and 3 counter-clockwise
  EXPECT_EQ(m.spin, (std::array<double, 4>{-1, 1, 1, -1}));
  auto out = simtest::x500Spec();
  out.props_out = true;
  EXPECT_EQ(sim::compileAirframe(out, 0.001).spin, (std::array<double, 4>{1, -1, -1, 1}));
}

TEST(Airframe, RejectsImpossibleSpecs) {
  auto s = simtest::x500Spec();
  s.mass_kg = 0;
  EXPECT_THROW(sim::compileAirframe(s, 0.001), std::invalid_argument);
  s = simtest::x500Spec();
  s.mass_kg = 10;  // more than the rotors can lift
  try {
    sim::compileAirframe(s, 0.001);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cannot hover"), std::string::npos);
  }
  s = simtest::x500Spec();
  s.inertia_kgm2 = {0.01, 0.01, 0.05};
  EXPECT_THROW(sim::compileAirframe(s, 0.001), std::invalid_argument);
  EXPECT_THROW(sim::compileAirframe(simtest::x500Spec(), 0), std::invalid_argument);
}

}  // namespace
