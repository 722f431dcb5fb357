#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <tuple>

#include "neatpilot/host/episode/genome_pilot.hpp"
#include "neatpilot/host/pilots/pilot_file.hpp"
#include "neatpilot/neat/genome_json.hpp"
#include "neatpilot/neat/operators.hpp"
#include "neatpilot/sim/units.hpp"

namespace {

namespace fs = std::filesystem;

// every weight zero except the named ones: outputs are easy to compute by hand
neat::Genome zeroGenome(int inputs) {
  neat::NeatParams p;
  p.inputs = inputs;
  p.outputs = host::kPilotOutputs;
  neat::Rng rng(1);
  auto g = neat::initialGenome(p, 0, rng);
  for (auto& c : g.connections) c.weight = 0;
  return g;
}

void setWeight(neat::Genome& g, int from, int output, double w) {
  for (auto& c : g.connections) {
    if (c.from == from && c.to == g.outputId(output)) c.weight = w;
  }
}

// the pilot's inputs and outputs as configured with these pilot.extra_inputs
host::PilotIo ioWithExtras(const char* extras) {
  host::Config c;
  c.set("pilot.extra_inputs", extras, "test");
  return host::pilotIoFrom(c);
}

double sig(double x) {
  return 1.0 / (1.0 + std::exp(-4.9 * x));
}

TEST(GenomePilot, ScalesTheImuAndMapsOutputsToSticks) {
  host::PilotIo io;
  io.acc_scale = 0.05;
  io.gyro_scale = 0.2;
  io.rc_min_us = 900;
  io.rc_max_us = 1900;
  auto g = zeroGenome(6);
  setWeight(g, 2, 0, 1.0);   // acc_z -> throttle
  setWeight(g, 3, 3, -2.0);  // gyro_x -> roll
  setWeight(g, 6, 1, 0.5);   // bias -> yaw
  host::GenomePilot pilot(g, io);
  sim::ImuSample imu;
  imu.specific_force_mps2 = {0, 0, 9.81};
  imu.gyro_radps = {0.5, 0, 0};
  sim::SimState truth;
  const auto st = pilot.act({0, &imu, &truth, {0, 0, 1}});
  EXPECT_NEAR(st.throttle_us, 900 + 1000 * sig(9.81 * 0.05), 1e-9);
  EXPECT_NEAR(st.roll_us, 900 + 1000 * sig(-2.0 * 0.5 * 0.2), 1e-9);
  EXPECT_NEAR(st.yaw_us, 900 + 1000 * sig(0.5), 1e-9);
  EXPECT_NEAR(st.pitch_us, 1400, 1e-9);  // output 0.5: centre of 900..1900 is 1400, not 1500
}

TEST(GenomePilot, ExtraInputsReadTargetOffsetInTheBodyFrame) {
  const auto io = ioWithExtras("target_body, altitude");
  ASSERT_EQ(io.inputCount(), 10);
  EXPECT_EQ(io.inputNames()[6], "target_body_x");
  EXPECT_EQ(io.inputNames()[9], "altitude");
  auto g = zeroGenome(10);
  setWeight(g, 7, 3, 1.0);  // target_body_y -> roll
  setWeight(g, 9, 0, 0.1);  // altitude -> throttle
  host::GenomePilot pilot(g, io);
  sim::ImuSample imu;
  sim::SimState truth;
  truth.position_m = {0, 0, 2};
  // yawed 90 degrees left: the target 1 m east is 1 m to the right (body -y)
  truth.attitude = sim::Quat(Eigen::AngleAxisd(sim::kPi / 2, sim::Vec3::UnitZ()));
  const auto st = pilot.act({0, &imu, &truth, {1, 0, 2}});
  EXPECT_NEAR(st.roll_us, 1000 + 1000 * sig(-1.0), 1e-9);
  EXPECT_NEAR(st.throttle_us, 1000 + 1000 * sig(0.2), 1e-9);
}

TEST(GenomePilot, TargetIntegralAccumulatesTheBodyOffsetClampsAndResets) {
  const auto io = ioWithExtras("target_integral_body");
  ASSERT_EQ(io.inputCount(), 9);
  EXPECT_EQ(io.inputNames()[6], "target_integral_body_x");
  auto g = zeroGenome(9);
  setWeight(g, 6, 2, 1.0);  // integral x -> pitch
  setWeight(g, 7, 3, 1.0);  // integral y -> roll
  host::GenomePilot pilot(g, io);
  sim::ImuSample imu;
  sim::SimState truth;
  truth.position_m = {0, 0, 1};
  // yawed 90 degrees left: a target 0.5 m east is 0.5 m to the right (body -y)
  truth.attitude = sim::Quat(Eigen::AngleAxisd(sim::kPi / 2, sim::Vec3::UnitZ()));
  const sim::Vec3 target{0.5, 0, 1};
  auto st = pilot.act({0.0, &imu, &truth, target});
  EXPECT_NEAR(st.roll_us, 1500, 1e-9);  // the first step has flown no time yet
  for (int i = 1; i <= 100; ++i) st = pilot.act({0.01 * i, &imu, &truth, target});
  EXPECT_NEAR(st.roll_us, 1000 + 1000 * sig(-0.5), 1e-6);  // 0.5 m for 1 s
  EXPECT_NEAR(st.pitch_us, 1500, 1e-6);
  for (int i = 101; i <= 1000; ++i) st = pilot.act({0.01 * i, &imu, &truth, target});
  EXPECT_NEAR(st.roll_us, 1000 + 1000 * sig(-host::kTargetIntegralLimit), 1e-6);
  // a gap in the stream counts as at most 0.1 s
  pilot.reset();
  pilot.act({0.0, &imu, &truth, target});
  st = pilot.act({5.0, &imu, &truth, target});
  EXPECT_NEAR(st.roll_us, 1000 + 1000 * sig(-0.05), 1e-6);
  pilot.reset();
  st = pilot.act({7.0, &imu, &truth, target});
  EXPECT_NEAR(st.roll_us, 1500, 1e-9);
}

TEST(GenomePilot, RejectsBadIoSettingsAndMismatchedGenomes) {
  // refused as the setting is made, before any pilot is built from it
  host::Config c;
  EXPECT_THROW(c.set("pilot.extra_inputs", "sonar", "test"), host::ConfigError);
  EXPECT_THROW(c.set("pilot.extra_inputs", "velocity,velocity", "test"), host::ConfigError);
  EXPECT_THROW((void)host::parseExtraInputs("velocity, sonar"), host::ConfigError);
  c.set("neat.bias_input", "-2", "test");
  c.set("neat.propagation", "synchronous", "test");
  EXPECT_THROW(c.set("neat.propagation", "sideways", "test"), host::ConfigError);
  EXPECT_EQ(host::pilotIoFrom(c).network.bias, -2.0);
  EXPECT_EQ(host::pilotIoFrom(c).network.propagation, neat::Propagation::Synchronous);
  c.set("pilot.extra_inputs", "velocity, target_body", "test");
  EXPECT_EQ(host::pilotIoFrom(c).extras,
            (std::vector{host::ExtraInput::Velocity, host::ExtraInput::TargetBody}));
  EXPECT_THROW(host::GenomePilot(zeroGenome(7), host::PilotIo{}), std::invalid_argument);
}

TEST(PilotFile, RoundTripsAndRejectsDamage) {
  host::PilotFile p;
  p.genome = zeroGenome(9);
  p.genome.connections[3].weight = 0.123456789012345678;
  p.io.extras = {host::ExtraInput::Velocity};
  p.io.rc_min_us = 900;
  p.generation = 42;
  p.io.network = {-0.5, neat::Propagation::Synchronous};
  p.episode_seed = 18446744073709551557ull;
  const auto path = (fs::temp_directory_path() / "neatpilot_pilot_file_test.json").string();
  host::writePilotFile(path, p);
  const auto back = host::readPilotFile(path);
  EXPECT_EQ(back.generation, 42);
  EXPECT_EQ(back.io.network.bias, -0.5);
  EXPECT_EQ(back.io.network.propagation, neat::Propagation::Synchronous);
  EXPECT_EQ(back.episode_seed, p.episode_seed);
  EXPECT_EQ(back.io.extras, p.io.extras);
  EXPECT_EQ(back.io.rc_min_us, 900);
  EXPECT_EQ(back.genome.connections[3].weight, p.genome.connections[3].weight);
  {
    std::ofstream out(path, std::ios::trunc);
    out << "{\"format\": \"neatpilot-pilot\", \"version\": 1, \"generation\": 1";
  }
  EXPECT_THROW(host::readPilotFile(path), neat::FormatError);
  {
    std::ofstream out(path, std::ios::trunc);
    out << "{\"format\": \"neatpilot-pilot\", \"version\": 9}";
  }
  try {
    host::readPilotFile(path);
    ADD_FAILURE() << "version 9 accepted";
  } catch (const neat::FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("version"), std::string::npos);
  }
  EXPECT_THROW(host::readPilotFile(path + ".missing"), std::runtime_error);
  fs::remove(path);
}

// the profile travels with the pilot: written from a configuration, read back key for key, and
// a key that is not a flight setting or a value the table refuses is an error naming it
TEST(PilotFile, CarriesItsProfileAndRefusesABadOne) {
  host::Config c;
  c.set("fc.angle_limit_deg", "20", "test");
  c.set("neat.population_size", "12", "test");
  host::PilotFile p;
  p.genome = zeroGenome(6);
  p.profile = host::profileOf(c);
  EXPECT_EQ(p.profile.at("fc.angle_limit_deg"), "20");
  EXPECT_EQ(p.profile.count("neat.population_size"), 0u);
  EXPECT_EQ(p.profile.count("msp.timeout_ms"), 0u);
  EXPECT_EQ(p.profile.count("airframe.mass_kg"), 1u);
  const auto path = (fs::temp_directory_path() / "neatpilot_pilot_profile_test.json").string();
  host::writePilotFile(path, p);
  EXPECT_EQ(host::readPilotFile(path).profile, p.profile);

  const auto pc = host::configForPilot(p.profile, {}, {"fc.angle_limit_deg=30", "train.seed=3"});
  ASSERT_EQ(pc.overrides.size(), 1u);
  EXPECT_EQ(pc.overrides[0].key, "fc.angle_limit_deg");
  EXPECT_EQ(pc.overrides[0].pilot_value, "20");
  EXPECT_EQ(pc.overrides[0].flight_value, "30");

  for (const auto& [key, value] :
       {std::pair{"neat.population_size", "12"}, std::pair{"fc.angle_limit_deg", "400"},
        std::pair{"fc.no_such_key", "1"}}) {
    auto bad = p;
    bad.profile[key] = value;
    host::writePilotFile(path, bad);
    try {
      host::readPilotFile(path);
      ADD_FAILURE() << key << " = " << value << " accepted";
    } catch (const neat::FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
  fs::remove(path);
}

// A profile written before a setting existed flew without it: the setting takes the value of
// that time (no stick feedforward in angle mode), not today's default; a profile that has the key
// keeps its value, and a file without a profile flies the defaults
TEST(PilotFile, AProfileOlderThanASettingFliesTheFcItWasTrainedOn) {
  auto profile = host::profileOf(host::Config());
  EXPECT_EQ(host::configForPilot(profile, {}, {}).config.getDouble("fc.level_f"), 50.0);
  profile.erase("fc.level_f");
  profile.erase("fc.angle_rate_feedforward");
  const auto old = host::configForPilot(profile, {}, {}).config;
  EXPECT_EQ(old.getDouble("fc.level_f"), 0.0);
  EXPECT_TRUE(old.getBool("fc.angle_rate_feedforward"));
  EXPECT_EQ(host::configForPilot({}, {}, {}).config.getDouble("fc.level_f"), 50.0);
}

// a pilot file is checked as the settings are: reversed or out-of-range sticks and bad scales
// are refused when it is read, so fly and evaluate refuse what export refuses
// a champion written before "succeeded" was the outcome's one word says "hovered"
TEST(PilotFile, ReadsTheOutcomeUnderItsEarlierName) {
  const auto old =
      host::readPilotFile(std::string(NEATPILOT_TESTDATA_DIR) + "/genomes/hover_robust.json");
  EXPECT_EQ(old.validation.succeeded, 8);
  host::PilotFile p;
  p.genome = zeroGenome(6);
  p.validation.episodes = 5;
  p.validation.succeeded = 3;
  const auto path = (fs::temp_directory_path() / "neatpilot_pilot_outcome_test.json").string();
  host::writePilotFile(path, p);
  EXPECT_NE(host::readFileText(path).find("\"succeeded\": 3"), std::string::npos);
  EXPECT_EQ(host::readPilotFile(path).validation.succeeded, 3);
  fs::remove(path);
}

TEST(PilotFile, RefusesStickRangesAndScalesThatCannotFly) {
  const auto path = (fs::temp_directory_path() / "neatpilot_pilot_io_test.json").string();
  for (const auto& [lo, hi, acc] : {std::tuple{1900.0, 1000.0, 0.05}, std::tuple{-1e5, 1e5, 0.05},
                                    std::tuple{1000.0, 2000.0, -1.0}}) {
    host::PilotFile p;
    p.genome = zeroGenome(6);
    p.io.rc_min_us = lo;
    p.io.rc_max_us = hi;
    p.io.acc_scale = acc;
    host::writePilotFile(path, p);
    try {
      host::readPilotFile(path);
      ADD_FAILURE() << lo << " " << hi << " " << acc << " accepted";
    } catch (const neat::FormatError& e) {
      EXPECT_NE(std::string(e.what()).find("io:"), std::string::npos) << e.what();
    }
  }
  host::Config c;
  c.set("pilot.rc_min_us", "1900", "test");
  c.set("pilot.rc_max_us", "1000", "test");
  EXPECT_THROW(host::pilotIoFrom(c), host::ConfigError);
  fs::remove(path);
}

}  // namespace

TEST(GenomePilotYaw, CentredYawLeavesTheStickAtCentre) {
  const auto io = host::pilotIoFrom(host::Config::load({}, {"pilot.yaw=centred"}));
  EXPECT_TRUE(io.yaw_centred);
  auto g = zeroGenome(io.inputCount());
  for (int out = 0; out < host::kPilotOutputs; ++out)
    setWeight(g, 6, out, 2.0);  // bias: full stick
  host::GenomePilot pilot(g, io);
  sim::SimState truth;
  sim::ImuSample imu;
  imu.specific_force_mps2 = {0, 0, 9.81};
  const auto st = pilot.act({0.0, &imu, &truth, {0, 0, 1.5}});
  EXPECT_EQ(st.yaw_us, 1500.0);
  EXPECT_GT(st.roll_us, 1900.0);  // the other sticks still follow the network
  host::PilotIo network = io;
  network.yaw_centred = false;
  host::GenomePilot free_yaw(g, network);
  EXPECT_GT(free_yaw.act({0.0, &imu, &truth, {0, 0, 1.5}}).yaw_us, 1900.0);
  EXPECT_THROW(host::pilotIoFrom(host::Config::load({}, {"pilot.yaw=sideways"})),
               host::ConfigError);
}
