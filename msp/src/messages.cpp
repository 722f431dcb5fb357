#include "neatpilot/msp/messages.hpp"

#include "neatpilot/msp/printable.hpp"

#include <algorithm>
#include <cmath>

namespace msp {
namespace {

template <class T>
std::optional<T> finish(const Reader& r, T&& value) {
  if (!r.ok()) return std::nullopt;
  return std::forward<T>(value);
}

void readStatusHead(Reader& r, StatusFields& s) {
  s.cycle_time_us = r.u16();
  s.i2c_errors = r.u16();
  s.sensors = r.u16();
  s.mode_flags = r.u32();
  s.pid_profile = r.u8();
}

// the Betaflight tail after bytes 13..14
void readStatusTail(Reader& r, StatusFields& s) {
  s.extra_mode_byte_count = static_cast<std::uint8_t>(r.u8() & 0x0F);
  for (std::size_t i = 0; i < s.extra_mode_byte_count; ++i) s.extra_mode_flags[i] = r.u8();
  s.arming_disable_flag_count = r.u8();
  s.arming_disable_flags = r.u32();
  if (!r.ok()) return;
  s.has_arming_flags = true;
  // later API versions append these one group at a time
  if (r.remaining() >= 1) s.config_state = r.u8();
  if (r.remaining() >= 2) s.cpu_temp_c = r.u16();
  if (r.remaining() >= 1) s.rate_profile_count = r.u8();
  if (r.remaining() >= 2) {
    s.battery_profile_count = r.u8();
    s.battery_profile = r.u8();
  }
}

void writeStatus(Writer& w, const StatusFields& s, bool extended) {
  w.u16(s.cycle_time_us);
  w.u16(s.i2c_errors);
  w.u16(s.sensors);
  w.u32(s.mode_flags);
  w.u8(s.pid_profile);
  if (!s.has_arming_flags) return;  // INAV's 11-byte form
  w.u16(s.cpu_load_percent);
  if (extended) {
    w.u8(s.pid_profile_count);
    w.u8(s.rate_profile);
  } else {
    w.u16(0);  // gyro cycle time, always 0
  }
  const auto n = std::min<std::uint8_t>(s.extra_mode_byte_count, 15);
  w.u8(n);
  for (std::size_t i = 0; i < n; ++i) w.u8(s.extra_mode_flags[i]);
  w.u8(s.arming_disable_flag_count);
  w.u32(s.arming_disable_flags);
  w.u8(s.config_state);
  w.u16(s.cpu_temp_c);
  w.u8(s.rate_profile_count);
  w.u8(s.battery_profile_count);
  w.u8(s.battery_profile);
}

template <class T>
std::optional<T> decodeStatus(Payload p, bool extended) {
  Reader r(p);
  T s;
  readStatusHead(r, s);
  if (!r.ok()) return std::nullopt;
  if (r.remaining() == 0) return s;  // INAV's short form
  s.cpu_load_percent = r.u16();
  if (extended) {
    s.pid_profile_count = r.u8();
    s.rate_profile = r.u8();
  } else {
    r.skip(2);
  }
  if (!r.ok()) return std::nullopt;
  readStatusTail(r, s);
  if (!r.ok()) return std::nullopt;
  return s;
}

template <std::size_t N>
void readArray(Reader& r, std::array<std::int16_t, N>& a) {
  for (auto& v : a) v = r.i16();
}
template <std::size_t N>
void writeArray(Writer& w, const std::array<std::int16_t, N>& a) {
  for (auto v : a) w.i16(v);
}

}  // namespace

// ---- identification ----

void ApiVersion::encode(Writer& w) const {
  w.u8(protocol);
  w.u8(major);
  w.u8(minor);
}
std::optional<ApiVersion> ApiVersion::decode(Payload p) {
  Reader r(p);
  ApiVersion v;
  v.protocol = r.u8();
  v.major = r.u8();
  v.minor = r.u8();
  return finish(r, std::move(v));
}

void FcVariant::encode(Writer& w) const {
  w.text(code, 4);
}
std::optional<FcVariant> FcVariant::decode(Payload p) {
  Reader r(p);
  FcVariant v;
  v.code = r.text(4);
  return finish(r, std::move(v));
}

std::string FcVersion::toString() const {
  if (!label.empty()) return label;
  if (major >= 20) {
    return std::to_string(2000 + major) + "." + std::to_string(minor) + "." + std::to_string(patch);
  }
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(patch);
}
void FcVersion::encode(Writer& w) const {
  w.u8(major);
  w.u8(minor);
  w.u8(patch);
  if (!label.empty()) w.pstring(label);
}
std::optional<FcVersion> FcVersion::decode(Payload p) {
  Reader r(p);
  FcVersion v;
  v.major = r.u8();
  v.minor = r.u8();
  v.patch = r.u8();
  if (r.ok() && r.remaining() > 0) v.label = r.pstring();
  return finish(r, std::move(v));
}

void BoardInfo::encode(Writer& w) const {
  w.text(board_id, 4);
  w.u16(hardware_revision);
  w.u8(osd_support);
  w.u8(capabilities);
  w.pstring(target_name);
  if (!has_details) return;
  w.pstring(board_name);
  w.pstring(manufacturer_id);
  w.bytes(signature);
  w.u8(mcu_type);
  w.u8(configuration_state);
  w.u16(gyro_rate_hz);
  w.u32(configuration_problems);
}
std::optional<BoardInfo> BoardInfo::decode(Payload p) {
  Reader r(p);
  BoardInfo b;
  b.board_id = r.text(4);
  b.hardware_revision = r.u16();
  b.osd_support = r.u8();
  b.capabilities = r.u8();
  b.target_name = r.pstring();
  if (!r.ok()) return std::nullopt;
  if (r.remaining() == 0) return b;
  b.board_name = r.pstring();
  b.manufacturer_id = r.pstring();
  r.bytes(b.signature);
  b.mcu_type = r.u8();
  b.configuration_state = r.u8();
  b.gyro_rate_hz = r.u16();
  b.configuration_problems = r.u32();
  b.has_details = r.ok();
  if (!r.ok()) return std::nullopt;
  return b;
}

void BuildInfo::encode(Writer& w) const {
  w.text(date, 11);
  w.text(time, 8);
  w.text(git_revision, 7);
}
std::optional<BuildInfo> BuildInfo::decode(Payload p) {
  Reader r(p);
  BuildInfo b;
  b.date = r.text(11);
  b.time = r.text(8);
  b.git_revision = r.text(7);
  return finish(r, std::move(b));
}

// ---- status ----

void Status::encode(Writer& w) const {
  writeStatus(w, *this, false);
}
std::optional<Status> Status::decode(Payload p) {
  return decodeStatus<Status>(p, false);
}
void StatusEx::encode(Writer& w) const {
  writeStatus(w, *this, true);
}
std::optional<StatusEx> StatusEx::decode(Payload p) {
  return decodeStatus<StatusEx>(p, true);
}

void InavStatus::encode(Writer& w) const {
  w.u16(cycle_time_us);
  w.u16(i2c_errors);
  w.u16(sensors);
  w.u16(cpu_load_percent);
  w.u8(profiles);
  w.u32(arming_flags);
  w.bytes(box_mode_bytes);
}
std::optional<InavStatus> InavStatus::decode(Payload p) {
  Reader r(p);
  InavStatus s;
  s.cycle_time_us = r.u16();
  s.i2c_errors = r.u16();
  s.sensors = r.u16();
  s.cpu_load_percent = r.u16();
  s.profiles = r.u8();
  s.arming_flags = r.u32();
  if (!r.ok()) return std::nullopt;
  s.box_mode_bytes.resize(r.remaining());
  r.bytes(s.box_mode_bytes);
  return finish(r, std::move(s));
}

// ---- sensors and outputs ----

void RawImu::encode(Writer& w) const {
  writeArray(w, acc);
  writeArray(w, gyro);
  writeArray(w, mag);
}
std::optional<RawImu> RawImu::decode(Payload p) {
  Reader r(p);
  RawImu m;
  readArray(r, m.acc);
  readArray(r, m.gyro);
  readArray(r, m.mag);
  return finish(r, std::move(m));
}

void Motor::encode(Writer& w) const {
  for (std::size_t i = 0; i < count && i < kMaxMotors; ++i) w.u16(value[i]);
}
// The closed loop's decoders fill the optional in place: a struct built field by field on the
// stack and then copied out whole stalls on store forwarding.
std::optional<Motor> Motor::decode(Payload p) {
  std::optional<Motor> out;
  if (p.size() % 2 != 0) return out;
  Reader r(p);
  Motor& m = out.emplace();
  m.count = static_cast<std::uint8_t>(std::min(p.size() / 2, kMaxMotors));
  for (std::size_t i = 0; i < m.count; ++i) m.value[i] = r.u16();
  if (!r.ok()) out.reset();
  return out;
}

void Rc::encode(Writer& w) const {
  for (std::size_t i = 0; i < count && i < kMaxChannels; ++i) w.u16(channel_us[i]);
}
std::optional<Rc> Rc::decode(Payload p) {
  if (p.size() % 2 != 0) return std::nullopt;
  Reader r(p);
  Rc m;
  m.count = static_cast<std::uint8_t>(std::min(p.size() / 2, kMaxChannels));
  for (std::size_t i = 0; i < m.count; ++i) m.channel_us[i] = r.u16();
  return finish(r, std::move(m));
}

void Attitude::encode(Writer& w) const {
  w.i16(roll_decideg);
  w.i16(pitch_decideg);
  w.i16(yaw_deg);
}
std::optional<Attitude> Attitude::decode(Payload p) {
  Reader r(p);
  Attitude a;
  a.roll_decideg = r.i16();
  a.pitch_decideg = r.i16();
  a.yaw_deg = r.i16();
  return finish(r, std::move(a));
}

void Altitude::encode(Writer& w) const {
  w.i32(altitude_cm);
  w.i16(vario_cmps);
  if (has_baro_altitude) w.i32(baro_altitude_cm);
}
std::optional<Altitude> Altitude::decode(Payload p) {
  Reader r(p);
  Altitude a;
  a.altitude_cm = r.i32();
  a.vario_cmps = r.i16();
  if (r.ok() && r.remaining() >= 4) {
    a.has_baro_altitude = true;
    a.baro_altitude_cm = r.i32();
  }
  return finish(r, std::move(a));
}

// ---- receiver and modes ----

void RxMap::encode(Writer& w) const {
  for (std::size_t i = 0; i < count && i < kMaxEntries; ++i) w.u8(map[i]);
}
std::optional<RxMap> RxMap::decode(Payload p) {
  if (p.empty()) return std::nullopt;
  RxMap m;
  m.count = static_cast<std::uint8_t>(std::min(p.size(), kMaxEntries));
  std::copy_n(p.begin(), m.count, m.map.begin());
  return m;
}

void BoxIds::encode(Writer& w) const {
  w.bytes(ids);
}
std::optional<BoxIds> BoxIds::decode(Payload p) {
  BoxIds b;
  b.ids.assign(p.begin(), p.end());
  return b;
}

void BoxNames::encode(Writer& w) const {
  for (const auto& n : names) {
    w.text(n, n.size());
    w.u8(';');
  }
}
std::optional<BoxNames> BoxNames::decode(Payload p) {
  BoxNames b;
  std::string current;
  for (auto c : p) {
    if (c == ';') {
      b.names.push_back(printable(current, false));
      current.clear();
    } else {
      current.push_back(static_cast<char>(c));
    }
  }
  if (!current.empty()) b.names.push_back(printable(current, false));
  return b;
}

std::uint8_t modeRangeStepFromUs(int us) {
  return static_cast<std::uint8_t>(std::clamp((us - 900) / 25, 0, 48));
}
int modeRangeUsFromStep(std::uint8_t step) {
  return 900 + 25 * step;
}

void ModeRanges::encode(Writer& w) const {
  for (const auto& m : ranges) {
    w.u8(m.permanent_id);
    w.u8(m.aux_index);
    w.u8(m.start_step);
    w.u8(m.end_step);
  }
}
std::optional<ModeRanges> ModeRanges::decode(Payload p) {
  if (p.size() % 4 != 0) return std::nullopt;
  Reader r(p);
  ModeRanges m;
  while (r.remaining() >= 4) {
    ModeRange range;
    range.permanent_id = r.u8();
    range.aux_index = r.u8();
    range.start_step = r.u8();
    range.end_step = r.u8();
    m.ranges.push_back(range);
  }
  return finish(r, std::move(m));
}

namespace {
// INAV sends each mixer weight as (weight + 2) * 1000 in a u16
std::uint16_t mixWire(double weight) {
  return static_cast<std::uint16_t>(std::lround(std::clamp(weight + 2.0, 0.0, 4.0) * 1000.0));
}
double mixWeight(std::uint16_t wire) {
  return wire / 1000.0 - 2.0;
}
void writeRule(Writer& w, const MotorMixRule& r) {
  w.u16(mixWire(r.throttle));
  w.u16(mixWire(r.roll));
  w.u16(mixWire(r.pitch));
  w.u16(mixWire(r.yaw));
}
MotorMixRule readRule(Reader& r) {
  MotorMixRule m;
  m.throttle = mixWeight(r.u16());
  m.roll = mixWeight(r.u16());
  m.pitch = mixWeight(r.u16());
  m.yaw = mixWeight(r.u16());
  return m;
}
}  // namespace

std::size_t MotorMixer::motorCount() const {
  std::size_t n = 0;
  while (n < rules.size() && rules[n].throttle != 0.0) ++n;
  return n;
}
void MotorMixer::encode(Writer& w) const {
  for (const auto& r : rules) writeRule(w, r);
}
std::optional<MotorMixer> MotorMixer::decode(Payload p) {
  if (p.size() % 8 != 0 || p.empty()) return std::nullopt;
  Reader r(p);
  MotorMixer m;
  // a second mixer profile may follow the first: both are the same size, keep the first
  const std::size_t count = p.size() / 8;
  const std::size_t keep = count > kMaxRules && count % 2 == 0 ? count / 2 : count;
  for (std::size_t i = 0; i < keep && i < kMaxRules; ++i) m.rules.push_back(readRule(r));
  return m;
}

void SetMotorMixer::encode(Writer& w) const {
  w.u8(index);
  writeRule(w, rule);
}
std::optional<SetMotorMixer> SetMotorMixer::decode(Payload p) {
  if (p.size() != 9) return std::nullopt;
  Reader r(p);
  SetMotorMixer m;
  m.index = r.u8();
  m.rule = readRule(r);
  return finish(r, std::move(m));
}

void InavMixer::encode(Writer& w) const {
  w.u8(motor_direction_inverted);
  w.u8(0);  // once yaw_jump_prevention_limit
  w.u8(motor_stop_on_low);
  w.u8(platform_type);
  w.u8(has_flaps);
  w.u16(applied_preset);
  w.u8(max_motors);
  w.u8(max_servos);
}
void FeatureConfig::encode(Writer& w) const {
  w.u32(mask);
}

std::optional<FeatureConfig> FeatureConfig::decode(Payload p) {
  if (p.size() != 4) return std::nullopt;
  Reader r(p);
  return FeatureConfig{r.u32()};
}

std::optional<InavMixer> InavMixer::decode(Payload p) {
  if (p.size() != 9) return std::nullopt;
  Reader r(p);
  InavMixer m;
  m.motor_direction_inverted = r.u8();
  r.u8();
  m.motor_stop_on_low = r.u8();
  m.platform_type = r.u8();
  m.has_flaps = r.u8();
  m.applied_preset = r.u16();
  m.max_motors = r.u8();
  m.max_servos = r.u8();
  return finish(r, std::move(m));
}

void SetModeRange::encode(Writer& w) const {
  w.u8(slot);
  w.u8(range.permanent_id);
  w.u8(range.aux_index);
  w.u8(range.start_step);
  w.u8(range.end_step);
  if (has_link) {
    w.u8(mode_logic);
    w.u8(linked_to);
  }
}
std::optional<SetModeRange> SetModeRange::decode(Payload p) {
  Reader r(p);
  SetModeRange m;
  m.slot = r.u8();
  m.range.permanent_id = r.u8();
  m.range.aux_index = r.u8();
  m.range.start_step = r.u8();
  m.range.end_step = r.u8();
  if (r.ok() && r.remaining() >= 2) {
    m.has_link = true;
    m.mode_logic = r.u8();
    m.linked_to = r.u8();
  }
  return finish(r, std::move(m));
}

void SetRawRc::encode(Writer& w) const {
  for (std::size_t i = 0; i < count && i < kMaxChannels; ++i) w.u16(channel_us[i]);
}
std::optional<SetRawRc> SetRawRc::decode(Payload p) {
  // the FC refuses more channels than it supports, and odd lengths
  if (p.size() % 2 != 0 || p.size() / 2 > kMaxChannels) return std::nullopt;
  Reader r(p);
  SetRawRc m;
  m.count = static_cast<std::uint8_t>(p.size() / 2);
  for (std::size_t i = 0; i < m.count; ++i) m.channel_us[i] = r.u16();
  return finish(r, std::move(m));
}

void SetMotor::encode(Writer& w) const {
  for (auto v : value) w.u16(v);
}
std::optional<SetMotor> SetMotor::decode(Payload p) {
  Reader r(p);
  SetMotor m;
  for (auto& v : m.value) v = r.u16();
  return finish(r, std::move(m));
}

void Reboot::encode(Writer& w) const {
  if (has_mode) w.u8(mode);
}
std::optional<Reboot> Reboot::decode(Payload p) {
  Reboot m;
  if (!p.empty()) {
    m.has_mode = true;
    m.mode = p[0];
  }
  return m;
}

void SetArmingDisabled::encode(Writer& w) const {
  w.u8(disable ? 1 : 0);
  if (has_runaway_takeoff) w.u8(runaway_takeoff_disable ? 1 : 0);
}
std::optional<SetArmingDisabled> SetArmingDisabled::decode(Payload p) {
  Reader r(p);
  SetArmingDisabled m;
  m.disable = r.u8() != 0;
  if (r.ok() && r.remaining() >= 1) {
    m.has_runaway_takeoff = true;
    m.runaway_takeoff_disable = r.u8() != 0;
  }
  return finish(r, std::move(m));
}

// ---- INAV settings ----

namespace {
// a NUL-terminated name at the start of the payload; nullopt without the NUL
std::optional<std::string> nameUntilNul(Payload p, std::size_t& after) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i] == 0) {
      after = i + 1;
      return std::string(p.begin(), p.begin() + static_cast<long>(i));
    }
  }
  return std::nullopt;
}
}  // namespace

void CommonSetting::encode(Writer& w) const {
  w.text(name, name.size());
  w.u8(0);
}
std::optional<CommonSetting> CommonSetting::decode(Payload p) {
  std::size_t after = 0;
  auto n = nameUntilNul(p, after);
  if (!n || n->empty()) return std::nullopt;
  return CommonSetting{*n};
}

void SetCommonSetting::encode(Writer& w) const {
  w.text(name, name.size());
  w.u8(0);
  w.bytes(value);
}
std::optional<SetCommonSetting> SetCommonSetting::decode(Payload p) {
  std::size_t after = 0;
  auto n = nameUntilNul(p, after);
  if (!n || n->empty() || after >= p.size()) return std::nullopt;
  return SetCommonSetting{*n, {p.begin() + static_cast<long>(after), p.end()}};
}

// ---- INAV HITL ----

SimulatorRequest SimulatorRequest::toggle(bool enable) {
  SimulatorRequest s;
  s.flags = enable ? sim_flag::kEnable : 0;
  s.has_sensor_data = false;
  return s;
}

void SimulatorRequest::encode(Writer& w) const {
  w.u8(kFormatVersion);
  w.u8(static_cast<std::uint8_t>(flags & 0xFF));
  if (!has_sensor_data) return;
  w.u8(gps_fix_type);
  w.u8(gps_num_sat);
  w.i32(gps_lat_e7);
  w.i32(gps_lon_e7);
  w.i32(gps_alt_cm);
  w.i16(gps_ground_speed_cmps);
  w.i16(gps_ground_course_decideg);
  writeArray(w, gps_vel_ned_cmps);
  writeArray(w, attitude_decideg);
  writeArray(w, acc_millig);
  writeArray(w, gyro_dps_x16);
  w.u32(baro_pa);
  writeArray(w, mag);
  if (flags & sim_flag::kExtBatteryVoltage) w.u8(vbat_decivolt);
  if (flags & sim_flag::kAirspeed) {
    w.u16(airspeed_cmps);
  } else if (flags & sim_flag::kExtendedFlags) {
    w.u16(0);  // the FC skips two bytes here
  }
  if (flags & sim_flag::kExtendedFlags) w.u8(static_cast<std::uint8_t>(flags >> 8));
}

// Mirrors INAV's sequential read: the flags decide which trailing fields are present.
std::optional<SimulatorRequest> SimulatorRequest::decode(Payload p) {
  std::optional<SimulatorRequest> out;
  Reader r(p);
  if (r.u8() != kFormatVersion) return out;
  SimulatorRequest& s = out.emplace();
  s.flags = r.u8();
  if (!r.ok()) {
    out.reset();
    return out;
  }
  s.has_sensor_data = p.size() >= kMinSensorPayload;
  if (!s.has_sensor_data) return out;
  s.gps_fix_type = r.u8();
  s.gps_num_sat = r.u8();
  s.gps_lat_e7 = r.i32();
  s.gps_lon_e7 = r.i32();
  s.gps_alt_cm = r.i32();
  s.gps_ground_speed_cmps = r.i16();
  s.gps_ground_course_decideg = r.i16();
  readArray(r, s.gps_vel_ned_cmps);
  readArray(r, s.attitude_decideg);
  readArray(r, s.acc_millig);
  readArray(r, s.gyro_dps_x16);
  s.baro_pa = r.u32();
  readArray(r, s.mag);
  if (s.flags & sim_flag::kExtBatteryVoltage) s.vbat_decivolt = r.u8();
  if (s.flags & sim_flag::kAirspeed) {
    s.airspeed_cmps = r.u16();
  } else if (s.flags & sim_flag::kExtendedFlags) {
    r.skip(2);
  }
  if (s.flags & sim_flag::kExtendedFlags) {
    s.flags = static_cast<std::uint16_t>(s.flags | (r.u8() << 8));
  }
  if (!r.ok()) out.reset();
  return out;
}

void SimulatorReply::encode(Writer& w) const {
  writeArray(w, stabilized);
  w.u8(status);
  w.i32(debug_value);
  writeArray(w, attitude_decideg);
  w.u8(255);  // no OSD data
}
std::optional<SimulatorReply> SimulatorReply::decode(Payload p) {
  std::optional<SimulatorReply> out;
  Reader r(p);
  SimulatorReply& s = out.emplace();
  readArray(r, s.stabilized);
  s.status = r.u8();
  s.debug_value = r.i32();
  readArray(r, s.attitude_decideg);
  if (!r.ok()) {
    out.reset();
    return out;
  }
  s.osd_bytes = r.remaining();
  return out;
}

}  // namespace msp
