// The shipped airframes load through the configuration and fly as physics says they should.
#include <gtest/gtest.h>

#include <cmath>

#include "neatpilot/host/config/config.hpp"
#include "neatpilot/host/config/sim_config.hpp"
#include "neatpilot/sim/airframe/rotors.hpp"
#include "neatpilot/sim/simulator.hpp"

namespace {

std::string airframePath(const std::string& name) {
  return std::string(NEATPILOT_TESTDATA_DIR) + "/../../configs/airframes/" + name + ".ini";
}

class ShippedAirframe : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedAirframe, HoversAtTheAnalyticRotorSpeed) {
  const auto config = host::Config::load({airframePath(GetParam())}, {"imu.gyro_noise_density=0"});
  const auto model = host::airframeModelFrom(config);
  EXPECT_EQ(model.spec.name, GetParam());
  // the thrust of four rotors at the analytic speed carries the weight exactly
  const double w = std::sqrt(model.weight_n / (4 * model.spec.thrust_coefficient));
  EXPECT_NEAR(model.hover_rotor_speed_radps, w, 1e-9 * w);
  EXPECT_GT(model.thrust_to_weight, 1.5);
  EXPECT_LT(model.hover_command, 0.8);

  const auto env = host::environmentFrom(config);
  sim::Simulator s(model, env);
  s.reset(sim::hoverPose(model, {0, 0, 3}), 7);
  for (int k = 0; k < 10000; ++k)
    s.step({model.hover_command, model.hover_command, model.hover_command, model.hover_command});
  EXPECT_NEAR(s.state().position_m.z(), 3, 1e-5) << GetParam();
  EXPECT_NEAR(s.state().velocity_mps.norm(), 0, 1e-6) << GetParam();
  EXPECT_NEAR(s.state().angular_velocity_radps.norm(), 0, 1e-9) << GetParam();
  EXPECT_FALSE(s.state().diverged);
}

TEST_P(ShippedAirframe, EachMotorHasBetaflightsMixerSign) {
  const auto model = host::airframeModelFrom(host::Config::load({airframePath(GetParam())}, {}));
  const double mixer[4][3] = {
      {-1, 1, 1}, {-1, -1, -1}, {1, 1, -1}, {1, -1, 1}};  // roll, pitch, yaw
  for (int i = 0; i < 4; ++i) {
    std::array<double, 4> speed{};
    speed.fill(model.hover_rotor_speed_radps);
    const sim::Vec3 base = sim::rotorWrench(model, speed, sim::Vec3::Zero()).torque_nm;
    speed[static_cast<std::size_t>(i)] *= 1.02;
    const sim::Vec3 d = sim::rotorWrench(model, speed, sim::Vec3::Zero()).torque_nm - base;
    for (int axis = 0; axis < 3; ++axis)
      EXPECT_GT(d[axis] * mixer[i][axis], 0) << GetParam() << " motor " << i + 1;
  }
}

INSTANTIATE_TEST_SUITE_P(Configs, ShippedAirframe,
                         ::testing::Values("x500", "fpv_5inch", "crazyflie2"));

TEST(AirframeConfig, BadAirframeIsAConfigError) {
  EXPECT_THROW(host::airframeModelFrom(host::Config::load({}, {"airframe.mass_kg=40"})),
               host::ConfigError);
  EXPECT_THROW(host::environmentFrom(host::Config::load({}, {"bounds.min_x_m=20"})),
               host::ConfigError);
  try {
    host::airframeModelFrom(host::Config::load({}, {"airframe.mass_kg=40"}));
  } catch (const host::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot hover"), std::string::npos) << e.what();
  }
}

}  // namespace
