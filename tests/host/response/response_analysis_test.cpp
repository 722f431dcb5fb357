// fc-response's measurements on systems whose answer is known: a first-order lag with and
// without dead time, an underdamped second-order step, and the first-order lag driven by the
// programme's own chirp.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "neatpilot/host/response/response_analysis.hpp"
#include "neatpilot/host/response/stick_programme.hpp"

namespace {

constexpr double kDt = 0.001;

// the first-order lag tau dy/dt = x - y, exact for a sample-and-hold input, x delayed by `delay`
// samples
std::vector<double> firstOrder(const std::vector<double>& x, double tau_s, std::size_t delay = 0) {
  const double a = 1 - std::exp(-kDt / tau_s);
  std::vector<double> y(x.size());
  double state = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    y[k] = state;
    const double in = k >= delay ? x[k - delay] : 0.0;
    state += a * (in - state);
  }
  return y;
}

TEST(StepMetrics, AFirstOrderLagRisesIn2Point2TimeConstants) {
  const double tau = 0.05;
  std::vector<double> y(1500);
  for (std::size_t k = 0; k < y.size(); ++k) {
    y[k] = 3.0 * (1 - std::exp(-static_cast<double>(k) * kDt / tau));
  }
  const auto m = host::stepMetrics(y, 0.0, kDt);
  EXPECT_NEAR(m.rise_ms, std::log(9.0) * tau * 1000, 0.02 * std::log(9.0) * tau * 1000);
  EXPECT_NEAR(m.delay_ms, -std::log(0.9) * tau * 1000, 0.02 * -std::log(0.9) * tau * 1000);
  EXPECT_NEAR(m.settle_ms, -std::log(0.05) * tau * 1000, 0.02 * -std::log(0.05) * tau * 1000);
  EXPECT_NEAR(m.overshoot_pct, 0.0, 1e-9);
}

TEST(StepMetrics, DeadTimeIsDelayAndADownwardStepMeasuresAlike) {
  const double tau = 0.03;
  std::vector<double> x(1200, -2.0);
  const auto y = firstOrder(x, tau, 12);
  const auto m = host::stepMetrics(y, 0.0, kDt);
  // 12 samples of dead time, then 10 % of the lag
  const double expected_delay = 12 + -std::log(0.9) * tau * 1000;
  EXPECT_NEAR(m.delay_ms, expected_delay, 0.02 * expected_delay);
  EXPECT_NEAR(m.rise_ms, std::log(9.0) * tau * 1000, 0.02 * std::log(9.0) * tau * 1000);
}

TEST(StepMetrics, AnUnderdampedSecondOrderOvershootsAsTheTextbookSays) {
  const double zeta = 0.5, wn = 2 * std::numbers::pi * 4;
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  std::vector<double> y(3000);
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double t = static_cast<double>(k) * kDt;
    y[k] = 1 - std::exp(-zeta * wn * t) *
                   (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t));
  }
  const auto m = host::stepMetrics(y, 0.0, kDt);
  const double expected = 100 * std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(m.overshoot_pct, expected, 0.3);
  EXPECT_GT(m.settle_ms, m.rise_ms + m.delay_ms);
}

TEST(StepMetrics, RefusesARecordThatCannotBeAStep) {
  EXPECT_THROW(host::stepMetrics(std::vector<double>(5, 1.0), 0.0, kDt), std::invalid_argument);
  EXPECT_THROW(host::stepMetrics(std::vector<double>(100, 1.0), 1.0, kDt), std::invalid_argument);
}

// the programme's chirp on one axis, as the sticks add it, a sample every kDt
std::vector<double> programmeChirp(host::ResponseAxis axis) {
  host::StickProgrammeSpec spec;
  spec.axes = {axis};
  const host::StickProgramme programme(spec);
  const auto& chirp = programme.parts().back();
  std::vector<double> x;
  for (double t = chirp.start_s; t < chirp.end_s; t += kDt) {
    x.push_back(programme.addedSetpoint(axis, t));
  }
  return x;
}

TEST(FrequencyResponse, RecoversAFirstOrderLagFromTheProgrammesChirp) {
  host::StickProgrammeSpec spec;
  spec.axes = {host::ResponseAxis::Roll};
  const host::StickProgramme programme(spec);
  const auto& chirp = programme.parts().back();
  ASSERT_EQ(chirp.kind, host::ProgrammePart::Kind::Chirp);
  std::vector<double> x;
  for (double t = chirp.start_s; t < chirp.end_s; t += kDt) {
    x.push_back(programme.addedSetpoint(host::ResponseAxis::Roll, t));
  }
  const double tau = 0.03;
  const auto y = firstOrder(x, tau);
  const auto bands = host::frequencyResponse(x, y, kDt);
  ASSERT_EQ(bands.size(), host::SpectralOptions{}.bands_hz.size());
  const double a = 1 - std::exp(-kDt / tau);
  for (const auto& b : bands) {
    // the lag as sampled: a z^-1 / (1 - (1 - a) z^-1)
    const auto z = std::polar(1.0, 2 * std::numbers::pi * b.hz * kDt);
    const auto h = a / (z - (1 - a));
    const double gain = std::pow(10.0, b.gain_db / 20);
    EXPECT_NEAR(gain / std::abs(h), 1.0, 0.02) << b.hz << " Hz";
    const double phase = std::arg(h) * 180 / std::numbers::pi;
    EXPECT_NEAR(b.phase_deg, phase, std::max(0.5, 0.02 * std::abs(phase))) << b.hz << " Hz";
    EXPECT_GT(b.coherence, 0.99) << b.hz << " Hz";
  }
}

// a signal through a 30 ms lag, with noise it does not explain
std::vector<double> noisyLag(const std::vector<double>& x, std::uint64_t seed) {
  auto y = firstOrder(x, 0.03);
  std::uint64_t state = seed;
  for (auto& v : y) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    v += 8.0 * (static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5);
  }
  return y;
}

TEST(FrequencyResponse, NoiseTheInputDoesNotExplainLowersTheCoherence) {
  const auto x = programmeChirp(host::ResponseAxis::Pitch);
  const auto y = noisyLag(x, 7);
  const auto bands = host::frequencyResponse(x, y, kDt);
  ASSERT_FALSE(bands.empty());
  EXPECT_LT(bands.back().coherence, 0.9);  // 20 Hz: the lag has left little of the input
}

TEST(FrequencyResponse, RepeatedRecordsAverageTheNoiseOut) {
  const auto x = programmeChirp(host::ResponseAxis::Pitch);
  // one record alone is what the single-record form gives
  const auto clean = firstOrder(x, 0.03);
  const host::SpectralRecord one{x, clean, {}};
  const auto single = host::frequencyResponse(x, clean, kDt);
  const auto as_records = host::frequencyResponse(std::span(&one, 1), kDt);
  ASSERT_EQ(single.size(), as_records.size());
  for (std::size_t i = 0; i < single.size(); ++i) {
    EXPECT_DOUBLE_EQ(single[i].gain_db, as_records[i].gain_db);
    EXPECT_DOUBLE_EQ(single[i].phase_deg, as_records[i].phase_deg);
  }
  // four plays with their own noise: coherence and gain nearer the truth than one play's
  std::vector<std::vector<double>> outputs;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) outputs.push_back(noisyLag(x, seed));
  std::vector<host::SpectralRecord> plays;
  for (const auto& y : outputs) plays.push_back({x, y, {}});
  const auto averaged = host::frequencyResponse(plays, kDt);
  const auto alone = host::frequencyResponse(x, outputs.front(), kDt);
  ASSERT_EQ(averaged.size(), alone.size());
  double error_alone = 0, error_averaged = 0;
  for (std::size_t i = 0; i < averaged.size(); ++i) {
    EXPECT_DOUBLE_EQ(averaged[i].hz, single[i].hz);
    error_alone += std::abs(alone[i].gain_db - single[i].gain_db);
    error_averaged += std::abs(averaged[i].gain_db - single[i].gain_db);
  }
  EXPECT_LT(error_averaged, 0.7 * error_alone);
  EXPECT_GT(averaged.back().coherence, alone.back().coherence);  // 20 Hz, where noise dominates
}

TEST(StickProgramme, RepeatsPlayEachAxissPartsAgainInOrder) {
  host::StickProgrammeSpec spec;
  spec.axes = {host::ResponseAxis::Roll, host::ResponseAxis::Yaw};
  spec.repeats = 3;
  const host::StickProgramme p(spec);
  ASSERT_EQ(p.parts().size(), 30u);  // 2 axes x 3 plays x (4 steps + a chirp)
  auto single_spec = spec;
  single_spec.repeats = 1;
  const host::StickProgramme once(single_spec);
  EXPECT_NEAR(p.duration_s() - spec.settle_s, 3 * (once.duration_s() - spec.settle_s), 1e-9);
  for (std::size_t i = 0; i < p.parts().size(); ++i) {
    EXPECT_EQ(p.parts()[i].axis, i < 15 ? host::ResponseAxis::Roll : host::ResponseAxis::Yaw);
    EXPECT_EQ(p.parts()[i].kind == host::ProgrammePart::Kind::Chirp, i % 5 == 4);
    if (i > 0) {
      EXPECT_GE(p.parts()[i].start_s, p.parts()[i - 1].end_s);
    }
  }
}

TEST(StickProgramme, EachAxisHasItsStepsAndChirpInTurnAndStartsAndEndsOnTheBaseline) {
  const host::StickProgramme p({});
  ASSERT_EQ(p.parts().size(), 15u);  // 3 axes x (2 sizes x 2 signs + a chirp)
  EXPECT_FALSE(p.heldSetpoint(host::ResponseAxis::Roll, 0.5).has_value());
  EXPECT_FALSE(p.heldSetpoint(host::ResponseAxis::Yaw, p.duration_s() - 0.5).has_value());
  EXPECT_EQ(p.addedSetpoint(host::ResponseAxis::Yaw, p.duration_s() - 0.5), 0.0);
  const auto& first = p.parts().front();
  const double hold = p.spec().step_hold_s;
  EXPECT_EQ(first.axis, host::ResponseAxis::Roll);
  EXPECT_EQ(*p.heldSetpoint(host::ResponseAxis::Roll, first.start_s + 0.1), first.amplitude);
  EXPECT_EQ(*p.heldSetpoint(host::ResponseAxis::Roll, first.end_s + 0.1), -first.amplitude);
  EXPECT_EQ(*p.heldSetpoint(host::ResponseAxis::Roll, first.end_s + hold + 0.1), 0.0);
  EXPECT_FALSE(p.heldSetpoint(host::ResponseAxis::Roll, first.end_s + hold + 1.0).has_value());
  EXPECT_FALSE(p.heldSetpoint(host::ResponseAxis::Pitch, first.start_s + 0.1).has_value());
  const auto& chirp = p.parts()[4];
  ASSERT_EQ(chirp.kind, host::ProgrammePart::Kind::Chirp);
  EXPECT_FALSE(p.heldSetpoint(host::ResponseAxis::Roll, chirp.start_s + 1).has_value());
  EXPECT_NE(p.addedSetpoint(host::ResponseAxis::Roll, chirp.start_s + 1), 0.0);
  for (std::size_t i = 1; i < p.parts().size(); ++i) {
    EXPECT_GE(p.parts()[i].start_s, p.parts()[i - 1].end_s);
  }
}

// the stick rests on its axis for a lead before each step, and only there
TEST(StickProgramme, EachStepHasALeadOnItsOwnAxis) {
  const host::StickProgramme p({});
  const double lead = p.spec().step_lead_s;
  ASSERT_GT(lead, 0.0);
  for (const auto& part : p.parts()) {
    const bool step = part.kind == host::ProgrammePart::Kind::Step;
    EXPECT_EQ(p.inStepLead(part.axis, part.start_s - 0.5 * lead), step);
    EXPECT_FALSE(p.inStepLead(part.axis, part.start_s));
    EXPECT_FALSE(p.inStepLead(part.axis, part.start_s - 1.5 * lead));
  }
  const auto& first = p.parts().front();
  EXPECT_FALSE(p.inStepLead(host::ResponseAxis::Pitch, first.start_s - 0.5 * lead));
}

}  // namespace
