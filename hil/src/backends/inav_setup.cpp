#include "neatpilot/hil/backends/inav_setup.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <tuple>

namespace hil {
namespace {

constexpr std::uint8_t kBoxArm = 0, kBoxAngle = 1;  // permanent mode ids

bool coversArm(const msp::ModeRange& r, std::uint8_t box) {
  return r.permanent_id == box && r.aux_index == 0 && r.enabled() &&
         msp::modeRangeUsFromStep(r.start_step) <= 1800 &&
         msp::modeRangeUsFromStep(r.end_step) >= 1900;  // around the 2000 us neatpilot sends
}

// a slot no enabled range uses
int freeSlot(const std::vector<msp::ModeRange>& ranges, std::vector<int>& taken) {
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    const int slot = static_cast<int>(i);
    if (!ranges[i].enabled() && std::find(taken.begin(), taken.end(), slot) == taken.end()) {
      taken.push_back(slot);
      return slot;
    }
  }
  return -1;
}

}  // namespace

const std::vector<msp::MotorMixRule>& quadXMixer() {
  // roll right and pitch nose-up positive, as INAV's PID outputs are; yaw as INAV's mixer
  // applies it (the rule's yaw is negated in the mix)
  static const std::vector<msp::MotorMixRule> rules{{1.0, -1.0, 1.0, -1.0},   // 1 rear-right
                                                    {1.0, -1.0, -1.0, 1.0},   // 2 front-right
                                                    {1.0, 1.0, 1.0, 1.0},     // 3 rear-left
                                                    {1.0, 1.0, -1.0, -1.0}};  // 4 front-left
  return rules;
}

std::vector<std::string> InavSetup::missing(bool acro) const {
  std::vector<std::string> m;
  if (!receiver_msp) m.push_back("receiver_type = MSP");
  if (!arm_range) m.push_back("ARM on AUX1 (1700..2100 us)");
  if (!acro && !angle_range) m.push_back("ANGLE on AUX1 (1700..2100 us)");
  if (acro && angle_range) m.push_back("ANGLE taken off AUX1 (acro mode)");
  if (!multirotor) m.push_back("platform MULTIROTOR");
  if (!quad_x_mixer)
    m.push_back("a Quad X motor mixer (" + std::to_string(motors) + " motors now)");
  return m;
}

bool InavSetup::gpsReady(const InavTune& t) const {
  const bool feature_on = features < 0 || (features & msp::FeatureConfig::kGps) != 0;
  return feature_on &&
         (!t.gps_provider_msp || gps_provider < 0 || gps_provider == kInavGpsProviderMsp);
}

double inavThrottleIdlePct(const FcTune& t) {
  return t.motor_idle * 100.0;
}

int inavAngleLimitDecideg(const FcTune& t) {
  return static_cast<int>(std::lround(t.angle_limit_deg * 10));
}

std::array<int, 7> levelValues(const InavLevelTune& t) {
  return {t.level_p,      t.level_lpf_hz,     t.rc_expo,    t.rate_decadps,
          t.rate_decadps, t.yaw_rate_decadps, t.rc_yaw_expo};
}

bool InavSetup::matches(const InavTune& t) const {
  const int limit = inavAngleLimitDecideg(t.shared);
  const double idle = inavThrottleIdlePct(t.shared);
  auto same_limit = [&](int have) { return have < 0 || have == limit; };
  bool same_level = true;
  if (t.level) {
    const auto want = levelValues(*t.level);
    for (std::size_t i = 0; i < level.size(); ++i) {
      same_level = same_level && (level[i].value < 0 || want[i] < 0 || level[i].value == want[i]);
    }
  }
  return (throttle_idle_pct < 0 || std::abs(throttle_idle_pct - idle) < 0.05) &&
         same_limit(roll_limit_decideg) && same_limit(pitch_limit_decideg) && same_level &&
         (!t.gps || gpsReady(t));
}

namespace {

// MSP2_COMMON_SETTING by name; empty when the FC has no such setting
std::vector<std::uint8_t> readSetting(msp::Client& client, const char* name) {
  std::array<std::uint8_t, 32> buf{};
  msp::Writer w(buf);
  msp::CommonSetting{name}.encode(w);
  const auto reply = client.request(msp::id::kCommonSetting, w.written());
  if (reply.direction != msp::Direction::Response) return {};
  return {reply.payload.begin(), reply.payload.end()};
}

}  // namespace

InavSetup readInavSetup(msp::Client& client, bool with_level) {
  InavSetup s;
  if (const auto idle = readSetting(client, "throttle_idle"); idle.size() == 4) {
    float v = 0;
    std::memcpy(&v, idle.data(), 4);  // a float, little-endian as INAV sends it
    s.throttle_idle_pct = v;
  }
  auto u16 = [&](const char* name) {
    const auto b = readSetting(client, name);
    return b.size() == 2 ? b[0] | b[1] << 8 : -1;
  };
  if (const auto p = readSetting(client, "gps_provider"); p.size() == 1) s.gps_provider = p[0];
  s.roll_limit_decideg = u16("max_angle_inclination_rll");
  s.pitch_limit_decideg = u16("max_angle_inclination_pit");
  // unsigned of one or two bytes, as each INAV release declares them
  for (auto& setting : s.level) {
    if (!with_level) break;
    const auto b = readSetting(client, setting.name);
    if (b.size() == 1 || b.size() == 2) {
      setting.value = b.size() == 1 ? b[0] : b[0] | b[1] << 8;
      setting.width = b.size();
    }
  }
  std::array<std::uint8_t, 32> buf{};
  msp::Writer w(buf);
  msp::CommonSetting{"receiver_type"}.encode(w);
  const auto reply = client.request(msp::id::kCommonSetting, w.written());
  if (reply.direction != msp::Direction::Response || reply.payload.size() != 1) {
    throw msp::ClientError(msp::ClientError::Kind::ErrorReply,
                           "cannot read receiver_type (MSP2_COMMON_SETTING refused)");
  }
  s.receiver_msp = reply.payload[0] == msp::kInavReceiverMsp;
  if (const auto f = client.request(msp::id::kFeatureConfig);
      f.direction == msp::Direction::Response) {
    if (const auto features = msp::FeatureConfig::decode(f.payload)) s.features = features->mask;
  }
  for (const auto& r : client.get<msp::ModeRanges>().ranges) {
    s.arm_range = s.arm_range || coversArm(r, kBoxArm);
    s.angle_range = s.angle_range || coversArm(r, kBoxAngle);
  }
  s.multirotor = client.get<msp::InavMixer>().platform_type == msp::InavMixer::kPlatformMultirotor;
  const auto mixer = client.get<msp::MotorMixer>();
  s.motors = mixer.motorCount();
  const auto& want = quadXMixer();
  s.quad_x_mixer =
      s.motors == want.size() &&
      std::equal(want.begin(), want.end(), mixer.rules.begin(),
                 [](const msp::MotorMixRule& a, const msp::MotorMixRule& b) {
                   auto near = [](double x, double y) { return std::abs(x - y) < 0.01; };
                   return near(a.throttle, b.throttle) && near(a.roll, b.roll) &&
                          near(a.pitch, b.pitch) && near(a.yaw, b.yaw);
                 });
  return s;
}

namespace {

// the tune the pilot shares with its virtual FC: idle, angle limits, and INAV's level loop
void provisionTune(msp::Client& client, const InavSetup& have, const InavTune& tune,
                   std::vector<std::string>& changed) {
  const double idle = inavThrottleIdlePct(tune.shared);
  const int limit_decideg = inavAngleLimitDecideg(tune.shared);
  if (have.throttle_idle_pct >= 0 && std::abs(have.throttle_idle_pct - idle) >= 0.05) {
    const auto v = static_cast<float>(idle);
    std::vector<std::uint8_t> bytes(4);
    std::memcpy(bytes.data(), &v, 4);
    client.set(msp::SetCommonSetting{"throttle_idle", bytes});
    char text[48];
    std::snprintf(text, sizeof text, "throttle_idle = %.1f %%", idle);
    changed.push_back(text);
  }
  for (const auto& [limit, name] :
       {std::pair{have.roll_limit_decideg, "max_angle_inclination_rll"},
        std::pair{have.pitch_limit_decideg, "max_angle_inclination_pit"}}) {
    if (limit < 0 || limit == limit_decideg) continue;
    const auto v = static_cast<std::uint16_t>(limit_decideg);
    client.set(msp::SetCommonSetting{
        name, {static_cast<std::uint8_t>(v & 0xFF), static_cast<std::uint8_t>(v >> 8)}});
    changed.push_back(std::string(name) + " = " + std::to_string(limit_decideg));
  }
  if (tune.level) {
    const auto want = levelValues(*tune.level);
    for (std::size_t i = 0; i < have.level.size(); ++i) {
      const auto& setting = have.level[i];
      if (setting.value < 0 || want[i] < 0 || setting.value == want[i]) continue;
      const auto v = static_cast<unsigned>(std::clamp(want[i], 0, 65535));
      std::vector<std::uint8_t> bytes{static_cast<std::uint8_t>(v & 0xFF)};
      if (setting.width == 2) bytes.push_back(static_cast<std::uint8_t>(v >> 8));
      client.set(msp::SetCommonSetting{setting.name, bytes});
      changed.push_back(std::string(setting.name) + " = " + std::to_string(want[i]));
    }
  }
}

}  // namespace

std::vector<std::string> provisionInav(msp::Client& client, const InavSetup& have,
                                       const InavTune& tune) {
  std::vector<std::string> changed;
  provisionTune(client, have, tune, changed);
  if (!have.receiver_msp) {
    client.set(msp::SetCommonSetting{"receiver_type", {msp::kInavReceiverMsp}});
    changed.push_back("receiver_type = MSP");
  }
  const bool acro = tune.shared.acro;
  if (acro && have.angle_range) {
    // acro: every ANGLE range the arm switch reaches cleared (a range of no width is off)
    const auto ranges = client.get<msp::ModeRanges>().ranges;
    for (std::size_t i = 0; i < ranges.size(); ++i) {
      if (!coversArm(ranges[i], kBoxAngle)) continue;
      msp::SetModeRange m;
      m.slot = static_cast<std::uint8_t>(i);
      m.range = {kBoxAngle, 0, 0, 0};
      client.set(m);
    }
    changed.push_back("ANGLE off AUX1");
  }
  if (!have.arm_range || (!acro && !have.angle_range)) {
    const auto ranges = client.get<msp::ModeRanges>().ranges;
    std::vector<int> taken;
    for (const auto& [present, box, name] :
         {std::tuple{have.arm_range, kBoxArm, "ARM on AUX1"},
          std::tuple{have.angle_range || acro, kBoxAngle, "ANGLE on AUX1"}}) {
      if (present) continue;
      const int slot = freeSlot(ranges, taken);
      if (slot < 0) {
        throw msp::ClientError(msp::ClientError::Kind::ErrorReply,
                               "no free mode range slot for " + std::string(name));
      }
      msp::SetModeRange m;
      m.slot = static_cast<std::uint8_t>(slot);
      m.range = {box, 0, msp::modeRangeStepFromUs(kArmRangeMinUs),
                 msp::modeRangeStepFromUs(kArmRangeMaxUs)};
      client.set(m);
      changed.push_back(name);
    }
  }
  if (!have.multirotor) {
    auto mixer = client.get<msp::InavMixer>();
    mixer.platform_type = msp::InavMixer::kPlatformMultirotor;
    client.set(msp::SetInavMixer{mixer});
    changed.push_back("platform MULTIROTOR");
  }
  if (!have.quad_x_mixer) {
    const auto& rules = quadXMixer();
    for (std::size_t i = 0; i < rules.size(); ++i) {
      client.set(msp::SetMotorMixer{static_cast<std::uint8_t>(i), rules[i]});
    }
    // a rule with throttle 0 after the fourth ends the list, whatever was there before
    client.set(msp::SetMotorMixer{static_cast<std::uint8_t>(rules.size()), {}});
    changed.push_back("Quad X motor mixer");
  }
  if (tune.gps && have.features >= 0 && (have.features & msp::FeatureConfig::kGps) == 0) {
    const auto mask = static_cast<std::uint32_t>(have.features) | msp::FeatureConfig::kGps;
    client.set(msp::SetFeatureConfig{{mask}});
    changed.push_back("feature GPS (HITL's fix)");
  }
  // a serial GPS protocol without a GPS port makes INAV drop the feature again at boot; the
  // MSP provider is driver-based, and HITL fills its solution
  if (tune.gps && tune.gps_provider_msp && have.gps_provider >= 0 &&
      have.gps_provider != kInavGpsProviderMsp) {
    client.set(
        msp::SetCommonSetting{"gps_provider", {static_cast<std::uint8_t>(kInavGpsProviderMsp)}});
    changed.push_back("gps_provider = MSP");
  }
  if (!changed.empty()) client.request(msp::id::kEepromWrite);
  return changed;
}

}  // namespace hil
