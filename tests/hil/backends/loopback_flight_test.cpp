// Whole closed loop in process: physics -> MSP_SIMULATOR frames -> virtual FC -> MSP_MOTOR ->
// physics, with the baseline pilot on MSP_SET_RAW_RC.
#include <gtest/gtest.h>

#include "../../sim/sim_fixtures.hpp"
#include "../rig.hpp"
#include "neatpilot/hil/backends/inav_hitl_backend.hpp"
#include "neatpilot/hil/backends/inav_units.hpp"
#include "neatpilot/hil/backends/loopback_backend.hpp"
#include "neatpilot/hil/backends/loopback_link.hpp"
#include "neatpilot/hil/fc/virtual_fc.hpp"
#include "neatpilot/hil/pilots/baseline_pilot.hpp"
#include "neatpilot/hil/session/session.hpp"
#include "neatpilot/msp/framing/decoder.hpp"
#include "neatpilot/msp/framing/encoder.hpp"
#include "neatpilot/msp/messages.hpp"

namespace {

// INAV HITL against a virtual FC in lockstep: one exchange, one FC loop
struct Loopback {
  explicit Loopback(const sim::AirframeModel& m, const sim::EnvironmentSpec& e,
                    const hil::VirtualFcConfig& fc_config = {})
      : model(m),
        env(e),
        backend(fc_config, {}),
        fc(backend.fc()),
        sim(model, env),
        pilot(backend.runtime().config, model) {}
  struct Flight {
    hil::SessionResult result;
    hil::DistanceTracker distance;
  };
  Flight fly(double seconds, sim::Vec3 target, std::uint64_t seed = 1) {
    sim::InitialPose ground;
    ground.position_m = {0, 0, model.spec.collision_box_m.z() / 2};
    sim.reset(ground, seed);
    backend.start();  // reboots the virtual FC
    hil::SessionSpec spec;
    spec.duration_s = seconds;
    hil::HoldPoint task(target);
    auto r = hil::runSession(sim, backend, pilot, task, spec, nullptr, nullptr);
    backend.stop();
    return {r, task.distance()};
  }
  const sim::AirframeModel& model;
  const sim::EnvironmentSpec& env;
  hil::LoopbackBackend backend;
  hil::VirtualFc& fc;
  sim::Simulator sim;
  hil::BaselinePilot pilot;
};

TEST(LoopbackFlight, BaselineHoversTheX500) {
  const auto model = sim::compileAirframe(simtest::x500Spec(), 0.001);
  const auto env = simtest::quietEnvironment();
  Loopback lb(model, env);
  const auto [r, d] = lb.fly(45, {0, 0, 1.5});
  EXPECT_EQ(r.end, hil::SessionEnd::Completed) << r.reason;
  EXPECT_TRUE(r.was_armed);
  EXPECT_LT(d.maxM(), 0.3);
  EXPECT_LT(d.meanM(), 0.1);
  std::printf("mean %.4f max %.4f tilt %.1f deg exchanges %llu\n", d.meanM(), d.maxM(),
              r.events.max_tilt_deg, static_cast<unsigned long long>(r.fc_exchanges));
  EXPECT_FALSE(lb.fc.hitlActive());  // stop() left HITL
  EXPECT_FALSE(lb.fc.core().armed());
}

// In acro the FC holds rates, not angles: the baseline levels the quad itself, with angle mode's
// gain, and hovers as it does in angle mode
TEST(LoopbackFlight, BaselineHoversInAcroByLevellingItself) {
  const auto model = sim::compileAirframe(simtest::x500Spec(), 0.001);
  const auto env = simtest::quietEnvironment();
  hil::VirtualFcConfig acro;
  acro.mode = hil::FlightMode::Acro;
  Loopback lb(model, env, acro);
  const auto [r, d] = lb.fly(30, {0.5, 0, 1.5});
  EXPECT_EQ(r.end, hil::SessionEnd::Completed) << r.reason;
  EXPECT_LT(d.finalM(), 0.1);
  EXPECT_LT(r.events.max_tilt_deg, 15.0);
  // and the FC did fly acro: the same pilot's angle-mode flight differs
  Loopback angle(model, env);
  EXPECT_NE(angle.fly(30, {0.5, 0, 1.5}).result.events.max_tilt_deg, r.events.max_tilt_deg);
}

// start() powers the virtual FC up afresh: a second flight of the same seed repeats the first to
// the bit, whatever the first left in the FC (its clock, estimator, arming latch)
TEST(LoopbackFlight, StartRebootsSoTheSameSeedFliesTheSameFlight) {
  const auto model = sim::compileAirframe(simtest::x500Spec(), 0.001);
  const auto env = simtest::quietEnvironment();
  Loopback lb(model, env);
  const auto first = lb.fly(8, {0.5, 0, 1.2}, 3);
  EXPECT_GT(lb.fc.clock(), 7.0);
  const auto second = lb.fly(8, {0.5, 0, 1.2}, 3);
  EXPECT_EQ(first.result.fc_exchanges, second.result.fc_exchanges);
  EXPECT_EQ(first.distance.meanM(), second.distance.meanM());
  EXPECT_EQ(first.distance.finalM(), second.distance.finalM());
  EXPECT_EQ(first.result.events.max_tilt_deg, second.result.events.max_tilt_deg);
}

// passes the host's bytes on and keeps the last MSP_SIMULATOR request with sensor data in them
class SimulatorTap final : public msp::Transport {
 public:
  explicit SimulatorTap(msp::Transport& inner) : inner_(inner) {}
  void write(std::span<const std::uint8_t> bytes) override {
    std::size_t pos = 0;
    while (pos < bytes.size()) {
      msp::DecodeEvent e;
      pos += decoder_.feed(bytes.subspan(pos), e);
      if (e != msp::DecodeEvent::Frame || decoder_.frame().cmd != msp::id::kInavSimulator) continue;
      const auto req = msp::SimulatorRequest::decode(decoder_.frame().payload);
      if (req && req->has_sensor_data) last = *req;
    }
    inner_.write(bytes);
  }
  std::size_t read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) override {
    return inner_.read(out, timeout);
  }
  std::string describe() const override { return "tap"; }
  std::optional<msp::SimulatorRequest> last;

 private:
  msp::Transport& inner_;
  msp::Decoder decoder_{msp::kMaxPayload};
};

// passes the FC's replies on, with every MSP_MOTOR value replaced by 65535
class MotorCorrupter final : public msp::Transport {
 public:
  explicit MotorCorrupter(msp::Transport& inner) : inner_(inner) {}
  void write(std::span<const std::uint8_t> bytes) override { inner_.write(bytes); }
  std::size_t read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) override {
    std::array<std::uint8_t, 4096> got{};
    const std::size_t n = inner_.read(got, timeout);
    std::size_t pos = 0, written = 0;
    while (pos < n) {
      msp::DecodeEvent e;
      pos += decoder_.feed(std::span<const std::uint8_t>(got.data() + pos, n - pos), e);
      if (e != msp::DecodeEvent::Frame) continue;
      const auto& f = decoder_.frame();
      std::vector<std::uint8_t> payload(f.payload.begin(), f.payload.end());
      if (f.cmd == msp::id::kMotor) std::fill(payload.begin(), payload.end(), 0xff);
      written += msp::encodeFrameBytes({f.version, f.direction, f.cmd, f.flags}, payload,
                                       out.subspan(written));
    }
    return written;
  }
  std::string describe() const override { return "corrupter"; }

 private:
  msp::Transport& inner_;
  msp::Decoder decoder_{msp::kMaxPayload};
};

// an FC whose motors read 65535 is broken, not at full throttle: the exchange says so
TEST(LoopbackFlight, ImplausibleMotorValuesEndTheExchangeWithTheReason) {
  hiltest::Rig rig;
  MotorCorrupter corrupt(rig.link);
  auto o = rig.options();
  hil::InavHitlBackend backend(corrupt, o);
  rig.fc.reboot();
  backend.start();
  hil::FcSensors sensors;
  sensors.imu.specific_force_mps2 = {0, 0, sim::kStandardGravity};
  try {
    backend.exchange(sensors);
    FAIL() << "65535 was flown";
  } catch (const msp::ClientError& e) {
    EXPECT_EQ(e.kind(), msp::ClientError::Kind::BadPayload);
    EXPECT_NE(std::string(e.what()).find("motor 1 at 65535"), std::string::npos) << e.what();
  }
  backend.stop();
}

// a GPS fix goes out only when asked for (hitl.gps); the truth attitude never does, since INAV
// skips the block under USE_IMU
TEST(LoopbackFlight, FramesCarryAGpsFixOnlyWhenAsked) {
  hiltest::Rig rig;
  SimulatorTap tap(rig.link);
  hil::FcSensors sensors;
  sensors.imu.specific_force_mps2 = {0, 0, sim::kStandardGravity};
  sensors.attitude = sim::quatFromEuler({0.2, -0.1, 1.0});
  sensors.position_m = {3, -4, 1.5};
  sensors.velocity_mps = {0.5, 0, 0};
  for (const bool gps : {false, true}) {
    auto o = rig.options();
    o.send_gps = gps;
    hil::InavHitlBackend backend(tap, o);
    rig.fc.reboot();
    backend.start();
    tap.last.reset();
    backend.exchange(sensors);
    ASSERT_TRUE(tap.last.has_value());
    const auto& req = *tap.last;
    EXPECT_EQ((req.flags & msp::sim_flag::kHasNewGpsData) != 0, gps);
    EXPECT_TRUE(req.flags & msp::sim_flag::kUseImu);
    EXPECT_EQ(req.attitude_decideg, (std::array<std::int16_t, 3>{0, 0, 0}));
    if (gps) {
      EXPECT_GE(req.gps_fix_type, 2);
      EXPECT_LT((hil::enuFromInavGps(req) - sensors.position_m).norm(), 0.02);
    } else {
      EXPECT_EQ(req.gps_fix_type, 0);
      EXPECT_EQ(req.gps_lat_e7, 0);
      EXPECT_EQ(req.gps_lon_e7, 0);
    }
    backend.stop();
  }
}

}  // namespace

namespace {

// the checks INAV HITL makes before flying, against the virtual FC (same code as for a board)
TEST(HitlChecks, ReceiverMustBeMspAndProvisioningSetsIt) {
  hiltest::Rig rig;
  rig.fc.reboot();
  msp::Client setup(rig.link);
  setup.set(msp::SetCommonSetting{"receiver_type", {msp::kInavReceiverSerial}});

  auto o = rig.options();
  hil::InavHitlBackend refuse(rig.link, o);
  try {
    refuse.start();
    FAIL() << "a serial receiver must be refused";
  } catch (const hil::FcNotReady& e) {
    EXPECT_NE(std::string(e.what()).find("receiver_type = MSP"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--provision"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(rig.fc.hitlActive());

  o.provision = true;
  hil::InavHitlBackend provision(rig.link, o);
  EXPECT_THROW(provision.start(), hil::FcNotReady);  // set, saved, rebooting: run again
  std::array<std::uint8_t, 32> buf{};
  msp::Writer w(buf);
  msp::CommonSetting{"receiver_type"}.encode(w);
  const auto reply = setup.request(msp::id::kCommonSetting, w.written());
  ASSERT_EQ(reply.payload.size(), 1u);
  EXPECT_EQ(reply.payload[0], msp::kInavReceiverMsp);
  hil::InavHitlBackend ok(rig.link, o);
  EXPECT_NO_THROW(ok.start());
  EXPECT_TRUE(rig.fc.hitlActive());
  ok.stop();
  EXPECT_FALSE(rig.fc.hitlActive());
}

}  // namespace
