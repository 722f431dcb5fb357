// What neatpilot needs of INAV before HITL: provisioning a fresh eeprom (a fake INAV peer that
// starts with nothing set), the GPS provider, and the Quad X mixer in INAV's wire format.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "../../sim/sim_fixtures.hpp"
#include "neatpilot/hil/backends/inav_hitl_backend.hpp"
#include "neatpilot/hil/backends/inav_setup.hpp"
#include "neatpilot/hil/backends/inav_units.hpp"
#include "neatpilot/hil/backends/loopback_link.hpp"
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
  // further settings by name, each its bytes as INAV sends them (a set keeps the width)
  std::map<std::string, std::vector<std::uint8_t>> settings;

 private:
  void answer(const msp::FrameView& f) {
    ++seen[f.cmd];
    std::array<std::uint8_t, 512> buf{};
    msp::Writer w(buf);
    bool ok = true;
    switch (f.cmd) {
      case msp::id::kCommonSetting: {
        const std::string name(f.payload.begin(), std::find(f.payload.begin(), f.payload.end(), 0));
        const auto other = settings.find(name);
        if (other != settings.end()) {
          w.bytes(other->second);
        } else if (name == "gps_provider" || name == "receiver_type") {
          w.u8(name == "gps_provider" ? gps_provider : receiver);
        } else {
          ok = false;  // a setting this INAV does not have
        }
        break;
      }
      case msp::id::kCommonSetSetting: {
        const auto s = msp::SetCommonSetting::decode(f.payload);
        const auto other = s ? settings.find(s->name) : settings.end();
        if (other != settings.end()) {
          ok = s->value.size() == other->second.size();
          if (ok) other->second = s->value;
          break;
        }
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

// A pilot of acro meets no ANGLE on the arm switch: provisioning clears it, and then nothing is
// missing for acro (while angle mode misses it again)
TEST(InavSetup, AcroProvisioningTakesAngleOffTheArmSwitch) {
  FreshInav fc;
  msp::Client client(fc);
  hil::provisionInav(client, hil::readInavSetup(client), hil::InavTune{});
  const auto angle = hil::readInavSetup(client);
  ASSERT_TRUE(angle.angle_range);
  hil::InavTune acro;
  acro.shared.acro = true;
  const auto wanted = angle.missing(true);
  ASSERT_EQ(wanted.size(), 1u);
  EXPECT_EQ(wanted.front(), "ANGLE taken off AUX1 (acro mode)");
  const auto changed = hil::provisionInav(client, angle, acro);
  EXPECT_EQ(changed, std::vector<std::string>{"ANGLE off AUX1"});
  const auto after = hil::readInavSetup(client);
  EXPECT_FALSE(after.angle_range);
  EXPECT_TRUE(after.arm_range);
  EXPECT_TRUE(after.missing(true).empty());
  EXPECT_EQ(after.missing(false).size(), 1u);
  EXPECT_TRUE(hil::provisionInav(client, after, acro).empty());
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

// fc.model = inav: the level loop and stick curve the pilot was trained on are set, each in
// the width the FC reports (INAV 9: the PIDs two bytes, rc_expo and the rates one); a pilot of
// Betaflight's angle mode leaves them, and an FC without the settings is not refused
TEST(InavSetup, AnInavModelPilotGetsTheLevelLoopItWasTrainedOn) {
  FreshInav fc;
  fc.settings = {{"mc_p_level", {20, 0}}, {"mc_i_level", {15, 0}}, {"rc_expo", {70}},
                 {"roll_rate", {20}},     {"pitch_rate", {20}},    {"yaw_rate", {20}},
                 {"rc_yaw_expo", {20}}};
  msp::Client client(fc);
  hil::provisionInav(client, hil::readInavSetup(client, true), hil::InavTune{});
  EXPECT_EQ(fc.settings["mc_p_level"], (std::vector<std::uint8_t>{20, 0}));
  EXPECT_EQ(hil::readInavSetup(client).level[0].value, -1) << "read only when asked";
  hil::InavTune inav;
  inav.level = hil::InavLevelTune{};  // INAV 9's defaults: nothing to set
  EXPECT_TRUE(hil::readInavSetup(client, true).matches(inav));
  inav.level = hil::InavLevelTune{300, 10, 50, 30};
  const auto have = hil::readInavSetup(client, true);
  EXPECT_EQ(have.level[0].value, 20);
  EXPECT_EQ(have.level[0].width, 2u);
  EXPECT_FALSE(have.matches(inav));
  const auto changed = hil::provisionInav(client, have, inav);
  EXPECT_EQ(changed.size(), 5u);
  EXPECT_EQ(changed.front(), "mc_p_level = 300");
  EXPECT_EQ(fc.settings["mc_p_level"], (std::vector<std::uint8_t>{300 & 0xFF, 300 >> 8}));
  EXPECT_EQ(fc.settings["mc_i_level"], (std::vector<std::uint8_t>{10, 0}));
  EXPECT_EQ(fc.settings["rc_expo"], (std::vector<std::uint8_t>{50}));
  EXPECT_EQ(fc.settings["roll_rate"], (std::vector<std::uint8_t>{30}));
  EXPECT_EQ(fc.settings["pitch_rate"], (std::vector<std::uint8_t>{30}));
  EXPECT_TRUE(hil::readInavSetup(client, true).matches(inav));
  EXPECT_TRUE(hil::provisionInav(client, hil::readInavSetup(client, true), inav).empty());
  // INAV's yaw curve, for a pilot trained on it
  inav.level = hil::InavLevelTune{300, 10, 50, 30, 35, 40};
  EXPECT_FALSE(hil::readInavSetup(client, true).matches(inav));
  EXPECT_EQ(hil::provisionInav(client, hil::readInavSetup(client, true), inav),
            (std::vector<std::string>{"yaw_rate = 35", "rc_yaw_expo = 40"}));
  EXPECT_EQ(fc.settings["yaw_rate"], (std::vector<std::uint8_t>{35}));
  EXPECT_EQ(fc.settings["rc_yaw_expo"], (std::vector<std::uint8_t>{40}));
  // a pilot of Betaflight's yaw curve leaves the FC's yaw as it is
  inav.level = hil::InavLevelTune{300, 10, 50, 30, -1, -1};
  EXPECT_TRUE(hil::readInavSetup(client, true).matches(inav));
  EXPECT_TRUE(hil::provisionInav(client, hil::readInavSetup(client, true), inav).empty());
  // an INAV without these settings: nothing to set, nothing refused
  FreshInav older;
  msp::Client old_client(older);
  hil::provisionInav(old_client, hil::readInavSetup(old_client, true), hil::InavTune{});
  EXPECT_TRUE(hil::readInavSetup(old_client, true).matches(inav));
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
  hil::InavTune inav_idle;
  inav_idle.shared = {60, 0.08};
  EXPECT_FALSE(s.matches(inav_idle));  // INAV's default idle would be set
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

}  // namespace
