// The virtual FC's accelerometer filter.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "neatpilot/hil/fc/biquad_lowpass.hpp"
#include "neatpilot/sim/units.hpp"

namespace {

TEST(BiquadLowpass, PassesDcAndCutsNoiseAtItsCutoff) {
  hil::BiquadLowpass3 f(15, 500);
  sim::Vec3 y;
  for (int i = 0; i < 100; ++i) y = f.apply({1, 2, 3});
  EXPECT_NEAR((y - sim::Vec3(1, 2, 3)).norm(), 0, 1e-12);  // primed with the first sample
  // a sine at the cutoff comes out 3 dB down; ten times above it, 40 dB down
  for (const auto& [hz, gain] : {std::pair{15.0, std::sqrt(0.5)}, std::pair{150.0, 0.0}}) {
    hil::BiquadLowpass3 g(15, 500);
    double peak = 0;
    for (int i = 0; i < 5000; ++i) {
      const double x = std::sin(2 * sim::kPi * hz * i / 500.0);
      const double out = g.apply({x, 0, 0}).x();
      if (i > 2500) peak = std::max(peak, std::abs(out));
    }
    EXPECT_NEAR(peak, gain, 0.03) << hz;
  }
  hil::BiquadLowpass3 off(0, 500);
  EXPECT_EQ(off.apply({5, 0, 0}).x(), 5);
}

}  // namespace
