#include "neatpilot/hil/session/estimate_agreement.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "neatpilot/sim/frames.hpp"
#include "neatpilot/sim/units.hpp"

namespace {

using sim::kDegToRad;

sim::SimState rolled(double roll_deg, double z_m) {
  sim::SimState s;
  s.attitude = sim::quatFromEuler({roll_deg * kDegToRad, 0, 0});
  s.position_m = {0, 0, z_m};
  return s;
}

TEST(EstimateComparer, MeasuresAttitudeAndAltitudeErrorsWhileArmed) {
  hil::EstimateComparer c(15);
  hil::FcOutput fc;
  fc.has_attitude_estimate = true;
  fc.estimate_roll_deg = 19;   // 1 degree short of a 20 degree bank
  c.add(rolled(20, 1.5), fc);  // disarmed: not counted
  fc.armed = true;
  c.add(rolled(20, 1.5), fc);
  fc.estimate_roll_deg = 2;
  fc.estimate_pitch_deg = -3;  // level truth: the pitch error is the larger
  fc.has_altitude_estimate = true;
  fc.estimate_altitude_m = 0.0;  // the FC counts from where it armed
  c.add(rolled(0, 1.5), fc);
  fc.has_attitude_estimate = false;
  fc.estimate_altitude_m = 1.2;  // 1 m up by the truth: 0.2 m over
  c.add(rolled(0, 2.5), fc);
  const auto r = c.result();
  EXPECT_EQ(r.attitude_samples, 2u);
  EXPECT_NEAR(r.attitude_error_mean_deg, 2.0, 1e-9);
  EXPECT_NEAR(r.attitude_error_max_deg, 3.0, 1e-9);
  EXPECT_EQ(r.banked_samples, 1u);
  EXPECT_NEAR(r.banked_error_max_deg, 1.0, 1e-9);
  EXPECT_NEAR(r.max_true_tilt_deg, 20.0, 1e-9);
  EXPECT_EQ(r.altitude_samples, 2u);
  EXPECT_NEAR(r.altitude_error_max_m, 0.2, 1e-9);
  EXPECT_NEAR(r.altitude_error_mean_m, 0.1, 1e-9);
}

// An FC whose estimate starts off zero (INAV's, still settling from the last flight) is off by
// that much: its first value is not taken as its zero
TEST(EstimateComparer, AnEstimateThatStartsOffIsOffByThatMuch) {
  hil::EstimateComparer c(15);
  hil::FcOutput fc;
  fc.armed = fc.has_altitude_estimate = true;
  fc.estimate_altitude_m = 1.1;
  c.add(rolled(0, 0.1), fc);
  fc.estimate_altitude_m = 2.5;
  c.add(rolled(0, 1.5), fc);
  EXPECT_NEAR(c.result().altitude_error_max_m, 1.1, 1e-9);
  EXPECT_NEAR(c.result().altitude_error_mean_m, 1.1, 1e-9);
}

TEST(EstimateComparer, AnglesWrapAround) {
  hil::EstimateComparer c(15);
  hil::FcOutput fc;
  fc.armed = fc.has_attitude_estimate = true;
  fc.estimate_roll_deg = -179;
  c.add(rolled(179, 0), fc);
  EXPECT_NEAR(c.result().attitude_error_max_deg, 2.0, 1e-6);
}

}  // namespace
