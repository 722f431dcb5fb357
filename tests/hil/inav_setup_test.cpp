// What neatpilot needs of INAV before HITL, and how it gets there: provisioning a fresh eeprom
// (a fake INAV peer that starts with nothing set), the arm switch held low until the FC's flags
// allow it (against the virtual FC's latch), the magnetometer that turns with the quad, the
// accelerometer filter INAV skips for HITL, and flights that never arm or are disarmed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <vector>

#include "../sim/sim_fixtures.hpp"
#include "neatpilot/hil/backends/inav_hitl_backend.hpp"
#include "neatpilot/hil/backends/inav_setup.hpp"
#include "neatpilot/hil/backends/inav_units.hpp"
#include "neatpilot/hil/backends/loopback_link.hpp"
#include "neatpilot/hil/fc/biquad_lowpass.hpp"
#include "neatpilot/hil/fc/virtual_fc.hpp"
#include "neatpilot/hil/pilots/baseline_pilot.hpp"
#include "neatpilot/hil/session/session.hpp"
#include "neatpilot/msp/framing/decoder.hpp"
#include "neatpilot/msp/framing/encoder.hpp"
#include "neatpilot/sim/simulator.hpp"

namespace {

// INAV as a fresh eeprom leaves it: serial receiver, no mode ranges, an airplane with no motor
// rules; it answers the requests provisioning makes and remembers what is set
class FreshInav final : public msp::Transport {
 public:
  void write(std::span<const std::uint8_t> bytes) override {
    std::size_t pos = 0;
    while (pos < bytes.size()) {
      msp::DecodeEvent e;
      pos += decoder_.feed(bytes.subspan(pos), e);
      if (e == msp::DecodeEvent::Frame) answer(decoder_.frame());
    }
  }
  std::size_t read(std::span<std::uint8_t> out, std::chrono::microseconds) override {
    const std::size_t n = std::min(out.size(), pending_.size());
    std::copy_n(pending_.begin(), n, out.begin());
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<long>(n));
    return n;
  }
  std::string describe() const override { return "fresh INAV"; }

  std::uint8_t receiver = msp::kInavReceiverSerial;
  std::uint8_t gps_provider = 0;      // UBLOX
  std::uint32_t features = 1u << 10;  // some feature, not GPS
  std::vector<msp::ModeRange> ranges = std::vector<msp::ModeRange>(20);
  msp::InavMixer mixer{0, 0, 1 /* airplane */, 0, 0, 12, 16};
  std::vector<msp::MotorMixRule> rules = std::vector<msp::MotorMixRule>(12);
  int saves = 0;
  std::map<std::uint16_t, int> seen;

 private:
  void answer(const msp::FrameView& f) {
    ++seen[f.cmd];
    std::array<std::uint8_t, 512> buf{};
    msp::Writer w(buf);
    bool ok = true;
    switch (f.cmd) {
      case msp::id::kCommonSetting: {
        const std::string name(f.payload.begin(), std::find(f.payload.begin(), f.payload.end(), 0));
        w.u8(name == "gps_provider" ? gps_provider : receiver);
        break;
      }
      case msp::id::kCommonSetSetting: {
        const auto s = msp::SetCommonSetting::decode(f.payload);
        ok = s && (s->name == "receiver_type" || s->name == "gps_provider") && s->value.size() == 1;
        if (ok) (s->name == "receiver_type" ? receiver : gps_provider) = s->value[0];
        break;
      }
      case msp::id::kFeatureConfig:
        w.u32(features);
        break;
      case msp::id::kSetFeatureConfig: {
        const auto m = msp::FeatureConfig::decode(f.payload);
        ok = m.has_value();
        if (ok) features = m->mask;
        break;
      }
      case msp::id::kModeRanges:
        msp::ModeRanges{ranges}.encode(w);
        break;
      case msp::id::kSetModeRange: {
        const auto m = msp::SetModeRange::decode(f.payload);
        ok = m && m->slot < ranges.size();
        if (ok) ranges[m->slot] = m->range;
        break;
      }
      case msp::id::kInavMixer:
        mixer.encode(w);
        break;
      case msp::id::kInavSetMixer: {
        const auto m = msp::InavMixer::decode(f.payload);
        ok = m.has_value();
        if (ok) mixer = *m;
        break;
      }
      case msp::id::kCommonMotorMixer:
        msp::MotorMixer{rules}.encode(w);
        break;
      case msp::id::kCommonSetMotorMixer: {
        const auto m = msp::SetMotorMixer::decode(f.payload);
        ok = m && m->index < rules.size();
        if (ok) rules[m->index] = m->rule;
        break;
      }
      case msp::id::kEepromWrite:
        ++saves;
        break;
      default:
        ok = false;
    }
    std::array<std::uint8_t, 600> frame{};
    const auto n = msp::encodeFrameBytes(
        {f.version, ok ? msp::Direction::Response : msp::Direction::Error, f.cmd, 0}, w.written(),
        frame);
    pending_.insert(pending_.end(), frame.begin(), frame.begin() + static_cast<long>(n));
  }
  msp::Decoder decoder_{msp::kMaxPayload};
  std::vector<std::uint8_t> pending_;
};

TEST(InavSetup, AFreshEepromIsProvisionedAndThenComplete) {
  FreshInav fc;
  msp::Client client(fc);
  const auto before = hil::readInavSetup(client);
  EXPECT_EQ(before.missing().size(), 5u);
  EXPECT_EQ(before.motors, 0u);
  const hil::InavTune tune;
  const auto changed = hil::provisionInav(client, before, tune);
  EXPECT_EQ(changed.size(), 5u);  // the fake says no throttle_idle, so that is left alone
  EXPECT_EQ(fc.saves, 1);
  const auto after = hil::readInavSetup(client);
  EXPECT_TRUE(after.missing().empty()) << after.missing().front();
  EXPECT_EQ(after.motors, 4u);
  EXPECT_EQ(fc.receiver, msp::kInavReceiverMsp);
  EXPECT_EQ(fc.mixer.platform_type, msp::InavMixer::kPlatformMultirotor);
  EXPECT_EQ(fc.mixer.max_motors, 12) << "the rest of the mixer settings were kept";
  // nothing is changed twice
  EXPECT_TRUE(hil::provisionInav(client, after, tune).empty());
  EXPECT_EQ(fc.saves, 1);
}

TEST(InavSetup, HitlGpsTurnsTheFeatureOnAndOnSitlTheMspProvider) {
  FreshInav fc;
  msp::Client client(fc);
  hil::provisionInav(client, hil::readInavSetup(client), hil::InavTune{});
  // a board: the feature, and the provider its own GPS needs is kept
  hil::InavTune board;
  board.gps = true;
  auto have = hil::readInavSetup(client);
  EXPECT_FALSE(have.matches(board));
  EXPECT_EQ(hil::provisionInav(client, have, board).size(), 1u);  // the feature alone
  EXPECT_EQ(fc.features, (1u << 10) | msp::FeatureConfig::kGps) << "other features were kept";
  EXPECT_EQ(fc.gps_provider, 0);
  EXPECT_TRUE(hil::readInavSetup(client).matches(board));
  // SITL has no GPS port: without the MSP provider INAV would drop the feature at boot
  hil::InavTune sitl = board;
  sitl.gps_provider_msp = true;
  have = hil::readInavSetup(client);
  EXPECT_FALSE(have.matches(sitl));
  hil::provisionInav(client, have, sitl);
  EXPECT_EQ(fc.gps_provider, hil::kInavGpsProviderMsp);
  EXPECT_TRUE(hil::readInavSetup(client).matches(sitl));
}

TEST(InavSetup, TheQuadXMixerTurnsTheQuadTheWayTheVirtualFcDoes) {
  // the rules in Betaflight's motor order must push each axis as the virtual FC's mixer does:
  // roll right lowers the right motors, pitch (nose down, +y in FLU) raises the rear ones, and
  // INAV's yaw (its rule negated in the mix) raises the clockwise props 1 and 4 for a left yaw
  const auto& q = hil::quadXMixer();
  ASSERT_EQ(q.size(), 4u);
  const sim::Vec3 hub[4] = {{-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}, {1, 1, 0}};  // RR FR RL FL
  const bool clockwise[4] = {true, false, false, true};
  for (int m = 0; m < 4; ++m) {
    EXPECT_EQ(q[m].throttle, 1.0);
    EXPECT_EQ(q[m].roll, hub[m].y() > 0 ? 1.0 : -1.0) << m;   // left side up for a right roll
    EXPECT_EQ(q[m].pitch, hub[m].x() < 0 ? 1.0 : -1.0) << m;  // rear up for nose down
    EXPECT_EQ(-q[m].yaw, clockwise[m] ? 1.0 : -1.0) << m;     // CW props up for a CCW yaw
  }
  // and the virtual FC says it has that mixer, so the checks pass against it too
  const auto rt = hil::compileFcConfig({});
  hil::VirtualFc vfc(rt, true);
  vfc.reboot();
  hil::LoopbackLink link(vfc);
  msp::Client client(link);
  const auto s = hil::readInavSetup(client);
  EXPECT_TRUE(s.missing().empty());
  EXPECT_NEAR(s.throttle_idle_pct, 5.5, 1e-5);  // its fc.motor_idle, which provisioning copies
  EXPECT_TRUE(s.matches(hil::InavTune{}));
  EXPECT_FALSE(s.matches(hil::InavTune{8.0}));  // INAV's default idle would be set
}

TEST(InavSetup, MixerRulesRoundTripInInavsWireFormat) {
  msp::SetMotorMixer m{2, {1.0, -0.5, 0.25, -1.0}};
  std::array<std::uint8_t, 16> buf{};
  msp::Writer w(buf);
  m.encode(w);
  ASSERT_EQ(w.written().size(), 9u);
  // (weight + 2) * 1000 as u16: throttle 1.0 -> 3000
  EXPECT_EQ(w.written()[1] | w.written()[2] << 8, 3000);
  const auto back = msp::SetMotorMixer::decode(w.written());
  ASSERT_TRUE(back);
  EXPECT_EQ(back->rule, m.rule);
  // INAV 9 sends two mixer profiles of 12 rules: the first is kept
  std::vector<msp::MotorMixRule> two(24);
  two[0] = {1, 1, 1, 1};
  two[12] = {1, -1, -1, -1};
  std::array<std::uint8_t, 256> b2{};
  msp::Writer w2(b2);
  msp::MotorMixer{two}.encode(w2);
  const auto decoded = msp::MotorMixer::decode(w2.written());
  ASSERT_TRUE(decoded);
  EXPECT_EQ(decoded->rules.size(), 12u);
  EXPECT_EQ(decoded->motorCount(), 1u);
}

TEST(InavUnits, TheMagnetometerTurnsWithTheQuad) {
  // heading east (the start pose): north lies to the left, +y in FLU
  auto m = hil::inavMagBody(sim::Quat::Identity());
  EXPECT_EQ(m[0], 0);
  EXPECT_EQ(m[1], 16000);
  EXPECT_EQ(m[2], 0);
  // turned 90 degrees left (nose north): north ahead
  m = hil::inavMagBody(sim::quatFromEuler({0, 0, sim::kPi / 2}));
  EXPECT_NEAR(m[0], 16000, 1);
  EXPECT_NEAR(m[1], 0, 1);
  // rolled right 30 degrees while heading east: the field gains a body z part
  m = hil::inavMagBody(sim::quatFromEuler({sim::kPi / 6, 0, 0}));
  EXPECT_NEAR(m[1], 16000 * std::cos(sim::kPi / 6), 1);
  EXPECT_NEAR(std::abs(m[2]), 8000, 1);
}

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

struct Rig {
  hil::VirtualFcRuntime rt = hil::compileFcConfig({});
  hil::VirtualFc fc{rt, true};
  hil::LoopbackLink link{fc};
  sim::AirframeModel model = sim::compileAirframe(simtest::x500Spec(), 0.001);
  sim::EnvironmentSpec env;
  sim::Simulator sim{model, env};
  hil::InavHitlOptions options() const {
    hil::InavHitlOptions o;
    o.lockstep = true;
    o.period_s = rt.dt_s;
    o.client.measure_rtt = false;
    return o;
  }
  void ground() {
    sim::InitialPose p;
    p.position_m = {0, 0, 0.1};
    sim.reset(p, 3);
  }
};

// AUX1 as the FC saw it, with what blocked arming at that moment
class RcTap final : public msp::Transport {
 public:
  RcTap(msp::Transport& inner, const hil::VirtualFc& fc) : inner_(inner), fc_(fc) {}
  void write(std::span<const std::uint8_t> bytes) override {
    std::size_t pos = 0;
    while (pos < bytes.size()) {
      msp::DecodeEvent e;
      pos += decoder_.feed(bytes.subspan(pos), e);
      if (e != msp::DecodeEvent::Frame || decoder_.frame().cmd != msp::id::kSetRawRc) continue;
      const auto rc = msp::SetRawRc::decode(decoder_.frame().payload);
      if (!rc || fc_.core().armed()) continue;
      const bool high = rc->channel_us[4] > 1700;
      const auto blocking = fc_.core().armingDisableFlags() & ~hil::arming_block::kArmSwitch;
      if (high && blocking != 0) ++raised_while_blocked;
      if (high) ++raised;
    }
    inner_.write(bytes);
  }
  std::size_t read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) override {
    return inner_.read(out, timeout);
  }
  std::string describe() const override { return "rc tap"; }
  int raised = 0, raised_while_blocked = 0;

 private:
  msp::Transport& inner_;
  const hil::VirtualFc& fc_;
  msp::Decoder decoder_{msp::kMaxPayload};
};

// the virtual FC dressed as an INAV 9 board on USB (a MATEKF405): its variant, version and board
// replies rewritten, the rest as it says; with `altitude_cm`, its MSP_ALTITUDE always says that
class BoardDisguise final : public msp::Transport {
 public:
  explicit BoardDisguise(msp::Transport& inner, std::optional<std::int32_t> altitude_cm = {})
      : inner_(inner), altitude_cm_(altitude_cm) {}
  int altitude_replies = 0;
  void write(std::span<const std::uint8_t> bytes) override { inner_.write(bytes); }
  std::size_t read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) override {
    if (pending_.empty()) {
      std::array<std::uint8_t, 4096> raw{};
      const auto n = inner_.read(raw, timeout);
      std::size_t pos = 0;
      while (pos < n) {
        msp::DecodeEvent e;
        pos += decoder_.feed(std::span<const std::uint8_t>(raw.data() + pos, n - pos), e);
        if (e != msp::DecodeEvent::Frame) continue;
        const auto& f = decoder_.frame();
        std::array<std::uint8_t, 256> body{};
        msp::Writer w(body);
        std::span<const std::uint8_t> payload = f.payload;
        if (f.cmd == msp::id::kFcVariant) {
          msp::FcVariant{"INAV"}.encode(w);
          payload = w.written();
        } else if (f.cmd == msp::id::kFcVersion) {
          msp::FcVersion v;
          v.major = 9;
          v.encode(w);
          payload = w.written();
        } else if (f.cmd == msp::id::kInavStatus && f.direction == msp::Direction::Response) {
          // a board calibrates on its own sensors at power-on; a lockstep FC's clock moves
          // only with HITL frames, so its boot calibration is reported done here
          auto st = *msp::InavStatus::decode(f.payload);
          st.arming_flags &= ~(1u << 9);  // SENSORS_CALIBRATING
          st.encode(w);
          payload = w.written();
        } else if (f.cmd == msp::id::kAltitude && f.direction == msp::Direction::Response &&
                   altitude_cm_) {
          auto a = *msp::Altitude::decode(f.payload);
          a.altitude_cm = *altitude_cm_;
          a.encode(w);
          payload = w.written();
          ++altitude_replies;
        } else if (f.cmd == msp::id::kBoardInfo) {
          auto b = *msp::BoardInfo::decode(f.payload);
          b.board_id = "MF4S";
          b.target_name = "MATEKF405";
          b.encode(w);
          payload = w.written();
        }
        std::array<std::uint8_t, 512> frame{};
        const auto len = msp::encodeFrame({f.version, f.direction, f.cmd, f.flags}, payload, frame);
        pending_.insert(pending_.end(), frame.begin(), frame.begin() + *len);
      }
    }
    const auto k = std::min(out.size(), pending_.size());
    std::copy_n(pending_.begin(), k, out.begin());
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(k));
    return k;
  }
  std::string describe() const override { return "disguised vfc"; }

 private:
  msp::Transport& inner_;
  std::optional<std::int32_t> altitude_cm_;
  msp::Decoder decoder_{msp::kMaxPayload};
  std::vector<std::uint8_t> pending_;
};

// starts a backend that provisions the FC: after provisioning it asks for a reboot, and the
// next start finds it all set
void startProvisioned(hil::InavHitlBackend& backend, hil::VirtualFc& fc) {
  try {
    backend.start();
  } catch (const hil::FcNotReady&) {
    fc.reboot();
    backend.start();
  }
}

// an INAV board drives motors, so fly refuses it without --props-off; SITL and the virtual FC
// spin none
TEST(InavHitl, ABoardOnUsbIsOneThatDrivesRealMotors) {
  Rig r;
  r.ground();
  r.fc.reboot();
  hil::InavHitlBackend vfc(r.link, r.options());
  vfc.start();
  EXPECT_FALSE(vfc.mayDriveRealMotors());
  vfc.stop();
  hil::VirtualFc fc(r.rt, true);
  hil::LoopbackLink link(fc);
  BoardDisguise board_link(link);
  auto o = r.options();
  o.provision = true;  // the virtual FC lacks what a board needs only in name (the ANGLE range)
  hil::InavHitlBackend board(board_link, o);
  startProvisioned(board, fc);
  EXPECT_TRUE(board.mayDriveRealMotors());
  EXPECT_FALSE(board.isSitl());
  EXPECT_TRUE(fc.hitlActive());
  board.stop();  // what fly does when it refuses the board for want of --props-off
  EXPECT_FALSE(fc.core().armed());
  EXPECT_FALSE(fc.hitlActive());
}

// INAV's altitude estimate on the ground can stay off its baro for good (an accelerometer bias it
// does not calibrate in HITL): AUX1 waits for it a while, then arms anyway, inside the deadline
// of a held start
TEST(InavArming, AnAltitudeEstimateThatNeverSettlesDelaysAHeldStartButDoesNotStopIt) {
  Rig r;
  sim::InitialPose hover;
  hover.position_m = {0, 0, 1.5};
  r.sim.reset(hover, 3);
  r.fc.reboot();
  BoardDisguise board_link(r.link, 80);  // 0.8 m on the ground, every time it is asked
  auto o = r.options();
  o.provision = true;
  hil::InavHitlBackend board(board_link, o);
  startProvisioned(board, r.fc);
  hil::BaselinePilot pilot(r.rt.config, r.model);
  hil::SessionSpec spec;
  hil::HoldPoint task({0, 0, 1});
  spec.duration_s = 2;
  spec.hold_until_armed = true;
  spec.arm_at_s = 0;
  const auto result = hil::runSession(r.sim, board, pilot, task, spec, nullptr, nullptr);
  board.stop();
  EXPECT_EQ(result.end, hil::SessionEnd::Completed) << result.reason;
  EXPECT_TRUE(result.was_armed);
  // it asked for the altitude on every arming poll (ten a second) before it gave up waiting:
  // 3 s of them, then one at most with each of the mode polls of a 2 s flight
  EXPECT_GE(board_link.altitude_replies, 30);
  EXPECT_LE(board_link.altitude_replies, 30 + 25);
}

TEST(InavArming, AuxOneWaitsUntilNothingElseBlocksArming) {
  Rig r;
  r.ground();
  r.fc.reboot();
  RcTap tap(r.link, r.fc);
  hil::InavHitlBackend backend(tap, r.options());
  backend.start();
  hil::BaselinePilot pilot(r.rt.config, r.model);
  hil::SessionSpec spec;
  hil::HoldPoint task({0, 0, 1});
  spec.duration_s = 3;
  spec.arm_at_s = 0;  // asked for at once: the FC is still calibrating then
  const auto result = hil::runSession(r.sim, backend, pilot, task, spec, nullptr, nullptr);
  backend.stop();
  EXPECT_TRUE(result.was_armed);
  EXPECT_EQ(result.end, hil::SessionEnd::Completed);
  EXPECT_GT(tap.raised, 0);
  EXPECT_EQ(tap.raised_while_blocked, 0);
}

TEST(InavArming, ALatchedSwitchIsLoweredAndRaisedAgain) {
  Rig r;
  r.ground();
  r.fc.reboot();
  hil::InavHitlBackend backend(r.link, r.options());
  backend.start();
  // AUX1 raised by hand while the FC calibrates: the switch latches, as on INAV
  msp::Client hand(r.link);
  hil::FcSensors rest;
  rest.imu.specific_force_mps2 = {0, 0, sim::kStandardGravity};
  for (int i = 0; i < 50; ++i) {
    backend.sendRc(std::array<std::uint16_t, 8>{1500, 1500, 1000, 1500, 2000, 1000, 1000, 1000});
    backend.exchange(rest);
  }
  for (int i = 0; i < 3000 && !(r.fc.core().armingDisableFlags() & hil::arming_block::kArmSwitch);
       ++i) {
    backend.sendRc(std::array<std::uint16_t, 8>{1500, 1500, 1000, 1500, 2000, 1000, 1000, 1000});
    backend.exchange(rest);
  }
  ASSERT_TRUE(r.fc.core().armingDisableFlags() & hil::arming_block::kArmSwitch)
      << "the virtual FC did not latch: nothing to test";
  hil::BaselinePilot pilot(r.rt.config, r.model);
  hil::SessionSpec spec;
  hil::HoldPoint task({0, 0, 1});
  spec.duration_s = 4;
  spec.arm_at_s = 0;
  const auto result = hil::runSession(r.sim, backend, pilot, task, spec, nullptr, nullptr);
  backend.stop();
  EXPECT_TRUE(result.was_armed) << result.reason;
}

// a backend whose FC arms, then lets go after a while; or never arms
class ScriptedFc final : public hil::FcBackend {
 public:
  ScriptedFc(int arm_at, int disarm_at) : arm_at_(arm_at), disarm_at_(disarm_at) {}
  std::string describe() const override { return "scripted"; }
  bool lockstep() const override { return true; }
  double periodS() const override { return 0.001; }
  void start() override {}
  hil::FcOutput exchange(const hil::FcSensors&) override {
    ++n_;
    hil::FcOutput o;
    o.armed = arm_at_ >= 0 && n_ >= arm_at_ && (disarm_at_ < 0 || n_ < disarm_at_);
    o.motors.fill(o.armed ? 0.6 : 0.0);
    return o;
  }
  void sendRc(std::span<const std::uint16_t>) override {}
  void stop() noexcept override {}
  msp::ClientStats linkStats() const override { return {}; }
  std::string disarmReason() const override { return "FAILSAFE RX_LINK"; }
  std::string armingBlockers() const override { return arm_at_ < 0 ? "RC_LINK" : ""; }
  bool mayDriveRealMotors() const override { return false; }

 private:
  int arm_at_, disarm_at_, n_ = 0;
};

// an FC that never arms and keeps the vertical accelerometer readings it was sent
class AccRecordingFc final : public hil::FcBackend {
 public:
  explicit AccRecordingFc(double period_s) : period_s_(period_s) {}
  std::string describe() const override { return "recording"; }
  bool lockstep() const override { return true; }
  double periodS() const override { return period_s_; }
  void start() override {}
  hil::FcOutput exchange(const hil::FcSensors& s) override {
    acc_z.push_back(s.imu.specific_force_mps2.z());
    return {};
  }
  void sendRc(std::span<const std::uint16_t>) override {}
  void stop() noexcept override {}
  msp::ClientStats linkStats() const override { return {}; }
  bool mayDriveRealMotors() const override { return false; }
  std::vector<double> acc_z;

 private:
  double period_s_;
};

double spreadAfter(const std::vector<double>& v, std::size_t skip) {
  double sum = 0, sq = 0;
  for (std::size_t i = skip; i < v.size(); ++i) sum += v[i], sq += v[i] * v[i];
  const double n = static_cast<double>(v.size() - skip);
  return std::sqrt(sq / n - (sum / n) * (sum / n));
}

TEST(Session, AnFcReadingAt100HzGetsTheAccelerometerMeanOverItsPeriod) {
  Rig r;
  r.env.imu.acc_noise_density = 0.004;  // 0.126 m/s^2 per sample at 1 kHz
  sim::Simulator noisy{r.model, r.env};
  sim::InitialPose p;
  p.position_m = {0, 0, 0.1};
  hil::SessionSpec spec;
  hil::HoldPoint task({0, 0, 1});
  spec.duration_s = 20;
  spec.arm_at_s = 100;
  hil::CentredSticksPilot pilot;
  AccRecordingFc every_step(0.001), every_second(0.002), every_tenth(0.01);
  for (auto* fc : {&every_step, &every_second, &every_tenth}) {
    noisy.reset(p, 3);
    hil::runSession(noisy, *fc, pilot, task, spec, nullptr, nullptr);
  }
  ASSERT_EQ(every_tenth.acc_z.size(), 2000u);
  // past the touchdown, the sensor sits still: what spreads is the noise
  const double full_rate = spreadAfter(every_step.acc_z, 2000);
  const double tenth = spreadAfter(every_tenth.acc_z, 200);
  EXPECT_NEAR(full_rate, 0.004 * std::sqrt(1000.0), 0.01);
  EXPECT_NEAR(tenth / full_rate, 1 / std::sqrt(10.0), 0.05);
  // at 500 Hz (SITL's rate) the last sample, as it is
  EXPECT_NEAR(spreadAfter(every_second.acc_z, 1000) / full_rate, 1.0, 0.1);
}

TEST(SessionEnd, AnFcThatLetsGoOrNeverArmsIsNeverACompletedFlight) {
  Rig r;
  hil::SessionSpec spec;
  hil::HoldPoint task({0, 0, 1});
  spec.duration_s = 3;
  hil::CentredSticksPilot pilot;
  r.ground();
  ScriptedFc disarms(900, 1500);
  auto result = hil::runSession(r.sim, disarms, pilot, task, spec, nullptr, nullptr);
  EXPECT_EQ(result.end, hil::SessionEnd::FcDisarmed);
  EXPECT_EQ(result.reason, "FAILSAFE RX_LINK");
  EXPECT_NEAR(result.flown_s, 1.5, 0.01);
  r.ground();
  ScriptedFc never(-1, -1);
  result = hil::runSession(r.sim, never, pilot, task, spec, nullptr, nullptr);
  EXPECT_EQ(result.end, hil::SessionEnd::NotArmed);
  EXPECT_NE(result.reason.find("RC_LINK"), std::string::npos) << result.reason;
  r.ground();
  ScriptedFc fine(900, -1);
  EXPECT_EQ(hil::runSession(r.sim, fine, pilot, task, spec, nullptr, nullptr).end,
            hil::SessionEnd::Completed);
}

}  // namespace
