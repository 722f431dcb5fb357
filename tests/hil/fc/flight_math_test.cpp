#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "neatpilot/hil/fc/flight_math.hpp"
#include "neatpilot/sim/rng.hpp"
#include "neatpilot/sim/units.hpp"

namespace {

using hil::MixerInput;

TEST(Rates, BetaflightActualRatesDefaults) {
  const hil::AxisRates r;  // rc_rate 7, super_rate 67, expo 0
  EXPECT_DOUBLE_EQ(hil::actualRate(r, 0.0), 0.0);
  EXPECT_NEAR(hil::actualRate(r, 1.0), 670.0, 1e-9);  // maximum rate
  EXPECT_NEAR(hil::actualRate(r, 0.5), 185.0, 1e-9);  // as the reference computes it
  EXPECT_NEAR(hil::actualRate(r, -0.5), -185.0, 1e-9);
  // the centre sensitivity is 10 * rc_rate deg/s per unit deflection
  EXPECT_NEAR(hil::actualRate(r, 1e-4) / 1e-4, 70.0, 0.1);
}

TEST(Rates, DeflectionForRateInvertsTheCurve) {
  for (const double expo : {0.0, 40.0}) {
    hil::AxisRates r;
    r.expo = expo;
    for (double x = -1.0; x <= 1.0; x += 0.05) {
      EXPECT_NEAR(hil::deflectionForRate(r, hil::actualRate(r, x)), x, 1e-9) << expo;
    }
    EXPECT_NEAR(hil::deflectionForRate(r, 5000), 1.0, 1e-9);  // beyond full stick: clamped
    EXPECT_NEAR(hil::deflectionForRate(r, -5000), -1.0, 1e-9);
  }
  hil::AxisRates linear;  // super rate at the centre rate: a straight line
  linear.super_rate = linear.rc_rate;
  EXPECT_NEAR(hil::deflectionForRate(linear, 35.0), 0.5, 1e-12);
}

// INAV's rcLookup at rc_expo 70: the stick's centre is soft (0.3 of linear), full stick is full
TEST(Rates, InavExpoCurve) {
  EXPECT_DOUBLE_EQ(hil::inavExpo(1.0, 70), 1.0);
  EXPECT_DOUBLE_EQ(hil::inavExpo(-1.0, 70), -1.0);
  EXPECT_NEAR(hil::inavExpo(0.1, 70), 0.1 * (0.3 + 0.7 * 0.01), 1e-12);
  EXPECT_DOUBLE_EQ(hil::inavExpo(0.4, 0), 0.4);
}

// Acro's rate curve and its inverse: Betaflight's actual rates on every axis, INAV's expo times
// its rate on every axis (roll and pitch: full stick 200 deg/s, a tenth of the stick
// 0.1 (0.3 + 0.7 0.01))
TEST(Rates, AcroRateAndDeflectionInvertEachOtherForBothModels) {
  hil::VirtualFcConfig bf, inav;
  inav.model = hil::FcModel::Inav;
  for (const auto& c : {bf, inav}) {
    for (std::size_t axis = 0; axis < 3; ++axis) {
      for (const double rate : {-150.0, -20.0, 0.0, 3.0, 40.0, 190.0}) {
        const double x = hil::deflectionForAcroRate(c, axis, rate);
        EXPECT_NEAR(hil::acroRateDps(c, axis, x), rate, 1e-6) << axis << " " << rate;
      }
    }
  }
  EXPECT_DOUBLE_EQ(hil::acroRateDps(bf, 0, 0.5), hil::actualRate(bf.rates[0], 0.5));
  EXPECT_NEAR(hil::acroRateDps(inav, 0, 1.0), 200.0, 1e-12);
  EXPECT_NEAR(hil::acroRateDps(inav, 1, 0.1), 200.0 * 0.1 * (0.3 + 0.7 * 0.01), 1e-12);
  // INAV's yaw: rc_yaw_expo 20 times yaw_rate 200; 0 keeps Betaflight's curve
  EXPECT_NEAR(hil::acroRateDps(inav, 2, 0.5), 200.0 * 0.5 * (0.8 + 0.2 * 0.25), 1e-12);
  auto before = inav;
  before.inav_yaw_rate_dps = 0;
  EXPECT_DOUBLE_EQ(hil::acroRateDps(before, 2, 0.5), hil::actualRate(inav.rates[2], 0.5));
  EXPECT_NEAR(hil::deflectionForAcroRate(before, 2, 100.0),
              hil::deflectionForRate(inav.rates[2], 100.0), 1e-9);
}

// The tilt a stick asks for and the stick for a tilt invert each other, for Betaflight's curve
// and INAV's, and the two models map the same stick to different tilts
TEST(Rates, AngleTargetAndDeflectionInvertEachOtherForBothModels) {
  hil::VirtualFcConfig bf, inav;
  inav.model = hil::FcModel::Inav;
  for (const auto& c : {bf, inav}) {
    for (const double angle : {-55.0, -8.0, -0.5, 0.0, 4.0, 30.0, 59.0}) {
      const double x = hil::deflectionForAngle(c, 0, angle);
      EXPECT_NEAR(hil::angleTargetDeg(c, 0, x), angle, 1e-6) << angle;
    }
    EXPECT_NEAR(hil::angleTargetDeg(c, 1, 1.0), c.angle_limit_deg, 1e-12);
    EXPECT_NEAR(hil::deflectionForAngle(c, 1, 500.0), 1.0, 1e-9);  // clamped to the limit
  }
  EXPECT_GT(std::abs(hil::angleTargetDeg(bf, 0, 0.2) - hil::angleTargetDeg(inav, 0, 0.2)), 0.5);
}

TEST(Attitude, Atan2ApproxMatchesTheLibraryInEveryQuadrant) {
  double worst = 0;
  for (int i = -3600; i <= 3600; ++i) {
    const double a = i * sim::kPi / 3600;
    for (const double r : {1e-3, 1.0, 250.0}) {
      const double y = r * std::sin(a), x = r * std::cos(a);
      worst = std::max(worst, std::abs(hil::atan2Approx(y, x) - std::atan2(y, x)));
    }
  }
  EXPECT_LT(worst, 3e-7);
  EXPECT_EQ(hil::atan2Approx(0, 0), 0);
  EXPECT_NEAR(hil::atan2Approx(-0.0, -1), -sim::kPi, 1e-9);
  // the FC's Euler angles agree with the exact conversion over the whole sphere
  sim::Rng rng(7);
  for (int k = 0; k < 2000; ++k) {
    const sim::Quat q =
        sim::Quat(rng.normal(), rng.normal(), rng.normal(), rng.normal()).normalized();
    const auto fast = hil::eulerFromQuatApprox(q);
    const auto exact = sim::eulerFromQuat(q);
    // angles within pi of each other, compared on the circle
    auto near = [](double a, double b) { return std::abs(std::remainder(a - b, 2 * sim::kPi)); };
    EXPECT_LT(near(fast.roll_rad, exact.roll_rad), 1e-6);
    EXPECT_LT(near(fast.pitch_rad, exact.pitch_rad), 1e-6);
    EXPECT_LT(near(fast.yaw_rad, exact.yaw_rad), 1e-6);
  }
}

TEST(Filters, Pt3IsThreeDecibelsDownAtItsCutoff) {
  // far above the cutoff the discrete stages behave as the analogue ones the factor is for
  const double dt = 1e-5, cutoff = 50;
  const double a = hil::pt3Alpha(cutoff, dt);
  // one stage y += a (x - y) is H(z) = a / (1 - (1 - a) z^-1); three of them in a row
  const std::complex<double> z = std::polar(1.0, 2.0 * sim::kPi * cutoff * dt);
  const double stage = std::abs(a / (1.0 - (1.0 - a) / z));
  EXPECT_NEAR(stage * stage * stage, std::sqrt(0.5), 0.01);
}

TEST(Rates, SticksAndThrottle) {
  EXPECT_DOUBLE_EQ(hil::stickDeflection(1500), 0.0);
  EXPECT_DOUBLE_EQ(hil::stickDeflection(2000), 1.0);
  EXPECT_DOUBLE_EQ(hil::stickDeflection(900), -1.0);  // clamped
  EXPECT_DOUBLE_EQ(hil::throttleFromRc(1000, 1050), 0.0);
  EXPECT_DOUBLE_EQ(hil::throttleFromRc(2000, 1050), 1.0);
  EXPECT_NEAR(hil::throttleFromRc(1525, 1050), 0.5, 1e-12);
}

TEST(Mixer, PureThrottleDrivesAllMotorsFromIdle) {
  const auto out = hil::mixQuadX({0, 0, 0, 0.0}, 0.055, false);
  for (double m : out) EXPECT_DOUBLE_EQ(m, 0.055);
  const auto half = hil::mixQuadX({0, 0, 0, 0.5}, 0.055, false);
  for (double m : half) EXPECT_DOUBLE_EQ(m, 0.055 + 0.945 * 0.5);
}

TEST(Mixer, AxesMatchBetaflightsQuadX) {
  // roll right lowers the right motors (1, 2); nose down lowers the front motors (2, 4);
  // a counter-clockwise yaw speeds the clockwise props (1, 4)
  auto delta = [](MixerInput in) {
    in.throttle = 0.5;
    const auto base = hil::mixQuadX({0, 0, 0, 0.5}, 0, true);
    const auto out = hil::mixQuadX(in, 0, true);
    return std::array<double, 4>{out[0] - base[0], out[1] - base[1], out[2] - base[2],
                                 out[3] - base[3]};
  };
  const auto roll = delta({0.1, 0, 0, 0});
  EXPECT_LT(roll[0], 0);
  EXPECT_LT(roll[1], 0);
  EXPECT_GT(roll[2], 0);
  EXPECT_GT(roll[3], 0);
  const auto pitch = delta({0, 0.1, 0, 0});
  EXPECT_GT(pitch[0], 0);
  EXPECT_LT(pitch[1], 0);
  EXPECT_GT(pitch[2], 0);
  EXPECT_LT(pitch[3], 0);
  const auto yaw = delta({0, 0, 0.1, 0});
  EXPECT_GT(yaw[0], 0);
  EXPECT_LT(yaw[1], 0);
  EXPECT_LT(yaw[2], 0);
  EXPECT_GT(yaw[3], 0);
  EXPECT_NEAR(roll[2], 0.1, 1e-12);
}

TEST(Mixer, LargeMixIsNormalisedAndFits) {
  const auto out = hil::mixQuadX({0.8, 0.8, 0, 0.5}, 0.0, true);
  double lo = 1, hi = 0;
  for (double m : out) {
    lo = std::min(lo, m);
    hi = std::max(hi, m);
  }
  EXPECT_NEAR(hi - lo, 1.0, 1e-12);  // range 3.2 scaled to 1
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 1.0);
}

TEST(Mixer, WithoutAirmodeAuthorityShrinksAtLowThrottle) {
  const auto off = hil::mixQuadX({0.2, 0, 0, 0.0}, 0.0, false);
  const auto on = hil::mixQuadX({0.2, 0, 0, 0.0}, 0.0, true);
  EXPECT_NEAR(off[2] - off[0], 0.2, 1e-12);  // half of the 0.4 spread
  EXPECT_NEAR(on[2] - on[0], 0.4, 1e-12);
  // airmode raises the throttle so that the low side keeps its authority at zero stick
  EXPECT_NEAR(on[0], 0.0, 1e-12);
}

TEST(Filters, Pt1Alpha) {
  EXPECT_NEAR(hil::pt1Alpha(100, 0.001), 0.001 / (1 / (2 * sim::kPi * 100) + 0.001), 1e-12);
  EXPECT_DOUBLE_EQ(hil::pt1Alpha(0, 0.001), 1.0);
}

}  // namespace
