#include "neatpilot/sim/sensors/imu_average.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

sim::ImuSample sample(double t, double ax, double gz) {
  return {t, sim::Vec3(ax, 0, 9.8), sim::Vec3(0, 0, gz)};
}

TEST(ImuAverage, AReadGetsTheAccelerometerMeanAndTheLatestGyro) {
  sim::ImuAverage avg;
  avg.add(sample(0.001, 1, 0.1));
  avg.add(sample(0.002, 2, 0.2));
  avg.add(sample(0.003, 6, 0.6));
  const auto m = avg.take(sample(0.003, 6, 0.6));
  EXPECT_DOUBLE_EQ(m.time_s, 0.003);
  EXPECT_DOUBLE_EQ(m.specific_force_mps2.x(), 3);
  EXPECT_DOUBLE_EQ(m.specific_force_mps2.z(), 9.8);
  EXPECT_DOUBLE_EQ(m.gyro_radps.z(), 0.6);
  // it starts over: the next read sees only what came after
  avg.add(sample(0.004, 5, 0.5));
  EXPECT_DOUBLE_EQ(avg.take(sample(9, 9, 9)).specific_force_mps2.x(), 5);
  // nothing since: the latest sample as it is
  EXPECT_DOUBLE_EQ(avg.take(sample(9, 7, 0.7)).specific_force_mps2.x(), 7);
}

TEST(ImuAverage, ASampleHeldOverSeveralStepsCountsOnce) {
  sim::ImuAverage avg;
  avg.add(sample(0.002, 1, 0));
  avg.add(sample(0.002, 1, 0));
  avg.add(sample(0.002, 1, 0));
  avg.add(sample(0.004, 4, 0));
  EXPECT_DOUBLE_EQ(avg.take(sample(9, 9, 9)).specific_force_mps2.x(), 2.5);
}

}  // namespace
