#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "neatpilot/sim/airframe/randomization.hpp"
#include "neatpilot/sim/rng.hpp"
#include "neatpilot/sim/sensors/imu_model.hpp"
#include "neatpilot/sim/wind.hpp"
#include "sim_fixtures.hpp"

namespace {

using sim::Vec3;

TEST(Rng, StreamsAreRepeatableAndIndependent) {
  sim::Rng a(sim::deriveSeed(5, {1, 2}));
  sim::Rng b(sim::deriveSeed(5, {1, 2}));
  sim::Rng c(sim::deriveSeed(5, {1, 3}));
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next();
    EXPECT_EQ(x, b.next());
    EXPECT_NE(x, c.next());
  }
  EXPECT_NE(sim::deriveSeed(1, {0}), sim::deriveSeed(2, {0}));
}

TEST(Rng, NormalMatchesTheGaussianDistribution) {
  sim::Rng r(3);
  double sum = 0, sq = 0, fourth = 0;
  const int n = 2000000;
  // counts per bin of width 0.5 over [-4, 4], and beyond
  std::array<int, 16> bins{};
  int beyond_3_5 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    sum += x;
    sq += x * x;
    fourth += x * x * x * x;
    if (std::abs(x) < 4) ++bins[static_cast<std::size_t>((x + 4) / 0.5)];
    if (std::abs(x) > 3.5) ++beyond_3_5;  // exercises the tail branch
  }
  EXPECT_NEAR(sum / n, 0, 0.003);
  EXPECT_NEAR(sq / n, 1, 0.003);
  EXPECT_NEAR(fourth / n, 3, 0.03);  // kurtosis of a normal
  const auto cdf = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  for (std::size_t b = 0; b < bins.size(); ++b) {
    const double lo = -4 + 0.5 * static_cast<double>(b);
    const double expected = n * (cdf(lo + 0.5) - cdf(lo));
    EXPECT_NEAR(bins[b], expected, 5 * std::sqrt(expected) + 5) << "bin from " << lo;
  }
  EXPECT_NEAR(beyond_3_5, n * 2 * (1 - cdf(3.5)), 5 * std::sqrt(n * 2 * (1 - cdf(3.5))));
}

TEST(Imu, WhiteNoiseSigmaFollowsDensityAndRate) {
  sim::ImuSpec spec;
  spec.rate_hz = 1000;
  spec.gyro_noise_density = 0.0003394;
  spec.acc_noise_density = 0.004;
  sim::ImuState st;
  sim::initImu(spec, 9, st);
  double gsq = 0, asq = 0;
  const int n = 50000;
  for (int i = 0; i < n; ++i) {
    sim::sampleImu(spec, i * 1e-3, Vec3(0, 0, 9.81), Vec3::Zero(), st);
    gsq += st.sample.gyro_radps.x() * st.sample.gyro_radps.x();
    const double a = st.sample.specific_force_mps2.z() - 9.81;
    asq += a * a;
  }
  EXPECT_NEAR(std::sqrt(gsq / n), 0.0003394 * std::sqrt(1000.0), 0.0003);  // 0.0107 rad/s
  EXPECT_NEAR(std::sqrt(asq / n), 0.004 * std::sqrt(1000.0), 0.003);       // 0.126 m/s^2
}

// the biases walk in 10 ms steps; after T seconds their spread over many IMUs must be
// random_walk * sqrt(T), the same as a walk stepped every sample, and they must hold between steps
TEST(Imu, BiasRandomWalkSpreadsWithTheSquareRootOfTime) {
  sim::ImuSpec spec;
  spec.rate_hz = 1000;
  spec.gyro_random_walk = 0.002;
  spec.acc_random_walk = 0.05;
  const int imus = 2000, samples = 2000;  // 2 s each
  double gyro_sq = 0, acc_sq = 0;
  int changes = 0;
  for (int k = 0; k < imus; ++k) {
    sim::ImuState st;
    sim::initImu(spec, 100 + static_cast<std::uint64_t>(k), st);
    double last = 0;
    for (int i = 0; i < samples; ++i) {
      sim::sampleImu(spec, i * 1e-3, Vec3::Zero(), Vec3::Zero(), st);
      if (k == 0 && st.gyro_bias.x() != last) ++changes;
      last = st.gyro_bias.x();
    }
    gyro_sq += st.gyro_bias.y() * st.gyro_bias.y();
    acc_sq += st.acc_bias.z() * st.acc_bias.z();
  }
  const double t = samples / spec.rate_hz;
  // a sample variance of 2000 draws is within 10 % of the true one far beyond 3 sigma
  EXPECT_NEAR(std::sqrt(gyro_sq / imus), 0.002 * std::sqrt(t), 0.1 * 0.002 * std::sqrt(t));
  EXPECT_NEAR(std::sqrt(acc_sq / imus), 0.05 * std::sqrt(t), 0.1 * 0.05 * std::sqrt(t));
  EXPECT_EQ(changes, static_cast<int>(t / sim::kBiasWalkPeriodS));
}

TEST(Imu, BiasQuantisationAndRange) {
  sim::ImuSpec spec;
  spec.gyro_bias_sigma = 0.01;
  spec.gyro_lsb_radps = 0.001;
  spec.acc_range_mps2 = 20;
  sim::ImuState st;
  sim::initImu(spec, 4, st);
  EXPECT_NE(st.gyro_bias.x(), 0);
  sim::sampleImu(spec, 0, Vec3(0, 0, 50), Vec3(0.12345, 0, 0), st);
  const double g = st.sample.gyro_radps.x();
  EXPECT_NEAR(g, 0.12345 + st.gyro_bias.x(), 0.0005 + 1e-12);
  EXPECT_NEAR(std::remainder(g, 0.001), 0, 1e-12);
  EXPECT_DOUBLE_EQ(st.sample.specific_force_mps2.z(), 20);  // saturated
}

TEST(Imu, NoiseIsRepeatableFromTheSeedAndDiffersBetweenSeeds) {
  sim::ImuSpec spec;
  spec.gyro_noise_density = 0.001;
  auto run = [&](std::uint64_t seed) {
    sim::ImuState st;
    sim::initImu(spec, seed, st);
    std::vector<double> v;
    for (int i = 0; i < 100; ++i) {
      sim::sampleImu(spec, 0, Vec3::Zero(), Vec3::Zero(), st);
      v.push_back(st.sample.gyro_radps.y());
    }
    return v;
  };
  EXPECT_EQ(run(1), run(1));
  EXPECT_NE(run(1), run(2));
}

TEST(Wind, GustsHaveTheConfiguredSpreadAndCorrelation) {
  sim::WindSpec spec;
  spec.mean_mps = {2, 0, 0};
  spec.gust_sigma_mps = 1.0;
  spec.gust_tau_s = 0.5;
  sim::WindState st;
  sim::initWind(spec, 11, st);
  const double dt = 0.01;
  const int n = 400000;
  double sum = 0, sq = 0, lag = 0;
  double prev = 0;
  const int lag_steps = 50;  // one tau
  std::vector<double> ring(lag_steps, 0.0);
  for (int i = 0; i < n; ++i) {
    const double x = sim::stepWind(spec, dt, st).x() - 2.0;
    sum += x;
    sq += x * x;
    if (i >= lag_steps) lag += x * ring[static_cast<std::size_t>(i % lag_steps)];
    ring[static_cast<std::size_t>(i % lag_steps)] = x;
    prev = x;
  }
  (void)prev;
  EXPECT_NEAR(sum / n, 0, 0.05);
  EXPECT_NEAR(std::sqrt(sq / n), 1.0, 0.05);
  // autocorrelation after one correlation time is e^-1
  EXPECT_NEAR(lag / (n - lag_steps) / (sq / n), std::exp(-1.0), 0.05);
}

TEST(Wind, GustsAreRepeatableFromTheSeed) {
  sim::WindSpec spec;
  spec.gust_sigma_mps = 2.0;
  auto run = [&](std::uint64_t seed) {
    sim::WindState st;
    sim::initWind(spec, seed, st);
    std::vector<double> v;
    for (int i = 0; i < 200; ++i) v.push_back(sim::stepWind(spec, 0.001, st).y());
    return v;
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

TEST(Randomization, OffLeavesTheModelAloneOnSpreadsIt) {
  const auto nominal = sim::compileAirframe(simtest::x500Spec(), 0.001);
  sim::RandomizationSpec r;
  const auto same = sim::randomizeEpisode(nominal, {}, {}, r, 1);
  EXPECT_EQ(same.model.spec.mass_kg, nominal.spec.mass_kg);
  r.enabled = true;
  r.mass_fraction = 0.1;
  r.thrust_fraction = 0.05;
  r.wind_speed_mps = 3;
  const auto a = sim::randomizeEpisode(nominal, {}, {}, r, 1);
  const auto b = sim::randomizeEpisode(nominal, {}, {}, r, 1);
  const auto c = sim::randomizeEpisode(nominal, {}, {}, r, 2);
  EXPECT_EQ(a.model.spec.mass_kg, b.model.spec.mass_kg);
  EXPECT_NE(a.model.spec.mass_kg, c.model.spec.mass_kg);
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const auto v = sim::randomizeEpisode(nominal, {}, {}, r, seed);
    EXPECT_LE(std::abs(v.model.spec.mass_kg / 2.0 - 1), 0.1);
    EXPECT_LE(v.wind.mean_mps.norm(), 3.0);
    // the derived constants follow the drawn spec
    EXPECT_NEAR(v.model.weight_n, v.model.spec.mass_kg * sim::kStandardGravity, 1e-12);
  }
}

}  // namespace

TEST(Randomization, SpreadInertiaStaysARigidBody) {
  // the x500's Izz is within 8 % of Ixx + Iyy: a 5 % spread per moment would break the triangle
  // inequality in some episodes, and compiling such an airframe throws
  const auto nominal = sim::compileAirframe(simtest::x500Spec(), 0.001);
  sim::RandomizationSpec r;
  r.enabled = true;
  r.inertia_fraction = 0.1;
  int capped = 0;
  for (std::uint64_t seed = 0; seed < 500; ++seed) {
    const auto v = sim::randomizeEpisode(nominal, {}, {}, r, seed);  // throws if not rigid
    const auto& i = v.model.spec.inertia_kgm2;
    EXPECT_LE(i.z(), i.x() + i.y() + 1e-15);
    capped += i.z() == i.x() + i.y();
  }
  EXPECT_GT(capped, 0) << "no draw reached the cap: the test would not see it broken";
}
