#include <gtest/gtest.h>

#include <limits>

#include "neatpilot/fwexport/fixed_point.hpp"

namespace {

constexpr fwexport::QFormat kQ16{16};

TEST(FixedPoint, ConversionRoundsToNearest) {
  EXPECT_EQ(fwexport::toFixed(1.0, kQ16), 65536);
  EXPECT_EQ(fwexport::toFixed(-0.5, kQ16), -32768);
  EXPECT_EQ(fwexport::toFixed(1.0 / 65536.0 * 0.6, kQ16), 1);
  EXPECT_DOUBLE_EQ(fwexport::fromFixed(98304, kQ16), 1.5);
  EXPECT_DOUBLE_EQ(kQ16.resolution(), 1.0 / 65536.0);
}

TEST(FixedPoint, ConversionSaturates) {
  EXPECT_EQ(fwexport::toFixed(1e9, kQ16), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(fwexport::toFixed(-1e9, kQ16), std::numeric_limits<std::int32_t>::min());
}

TEST(FixedPoint, MultiplyMatchesRealProductWithinHalfAnLsb) {
  for (double a : {-3.7, -1.0, 0.001, 0.5, 2.25, 100.0}) {
    for (double b : {-2.0, -0.3, 0.75, 1.0, 7.5}) {
      const auto fa = fwexport::toFixed(a, kQ16), fb = fwexport::toFixed(b, kQ16);
      const double exact = fwexport::fromFixed(fa, kQ16) * fwexport::fromFixed(fb, kQ16);
      EXPECT_NEAR(fwexport::fromFixed(fwexport::mulFixed(fa, fb, kQ16), kQ16), exact,
                  kQ16.resolution() / 2 + 1e-12);
    }
  }
}

TEST(FixedPoint, MultiplySaturatesInsteadOfOverflowing) {
  const auto big = fwexport::toFixed(30000.0, kQ16);
  EXPECT_EQ(fwexport::mulFixed(big, big, kQ16), std::numeric_limits<std::int32_t>::max());
  EXPECT_EQ(fwexport::mulFixed(big, -big, kQ16), std::numeric_limits<std::int32_t>::min());
}

}  // namespace
