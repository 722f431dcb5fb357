#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "neatpilot/msp/messages.hpp"

namespace {

template <class Msg>
std::vector<std::uint8_t> bytesOf(const Msg& m) {
  std::array<std::uint8_t, 1024> buf{};
  msp::Writer w(buf);
  m.encode(w);
  EXPECT_TRUE(w.ok());
  return {w.written().begin(), w.written().end()};
}

// encode -> decode -> encode must give the same bytes, and decode must reject a cut payload
template <class Msg>
Msg roundTrip(const Msg& m, std::size_t expected_size) {
  const auto bytes = bytesOf(m);
  EXPECT_EQ(bytes.size(), expected_size);
  auto back = Msg::decode(bytes);
  EXPECT_TRUE(back.has_value());
  if (!back) return Msg{};
  EXPECT_EQ(bytesOf(*back), bytes);
  return *back;
}

TEST(Messages, ApiVersion) {
  const auto m = roundTrip(msp::ApiVersion{0, 1, 49}, 3);
  EXPECT_EQ(m.minor, 49);
  EXPECT_FALSE(msp::ApiVersion::decode(std::vector<std::uint8_t>{0, 1}));
}

TEST(Messages, FcVariant) {
  EXPECT_EQ(roundTrip(msp::FcVariant{"INAV"}, 4).code, "INAV");
  EXPECT_FALSE(msp::FcVariant::decode(std::vector<std::uint8_t>{'B', 'T'}));
}

TEST(Messages, FcVersionClassicAndCalendar) {
  const auto classic = roundTrip(msp::FcVersion{8, 0, 1, ""}, 3);
  EXPECT_EQ(classic.toString(), "8.0.1");
  EXPECT_FALSE(classic.isCalendarVersion());
  const auto cal = roundTrip(msp::FcVersion{25, 12, 2, "2025.12.2"}, 3 + 1 + 9);
  EXPECT_EQ(cal.toString(), "2025.12.2");
  EXPECT_TRUE(cal.isCalendarVersion());
  // calendar form without the label (Betaflight leaves it out on VTX ports)
  EXPECT_EQ(msp::FcVersion::decode(std::vector<std::uint8_t>{25, 12, 2})->toString(), "2025.12.2");
}

TEST(Messages, BoardInfoBetaflightAndInavForms) {
  msp::BoardInfo inav;
  inav.board_id = "MTKS";
  inav.hardware_revision = 3;
  inav.target_name = "MATEKF405";
  const auto back = roundTrip(inav, 4 + 2 + 1 + 1 + 1 + 9);
  EXPECT_FALSE(back.has_details);
  EXPECT_EQ(back.target_name, "MATEKF405");

  msp::BoardInfo bf = inav;
  bf.has_details = true;
  bf.board_name = "MATEKF405SE";
  bf.manufacturer_id = "MTKS";
  bf.mcu_type = 3;
  bf.gyro_rate_hz = 8000;
  bf.configuration_problems = 2;
  const auto bf_back = roundTrip(bf, 18 + 12 + 5 + 32 + 1 + 1 + 2 + 4);
  EXPECT_EQ(bf_back.gyro_rate_hz, 8000);
  EXPECT_EQ(bf_back.configuration_problems, 2u);
}

// an FC's names reach the console: what a terminal would act on arrives escaped
TEST(Messages, AnFcsNamesArriveWithoutTerminalEscapes) {
  msp::BoardInfo b;
  b.board_id = "SITL";
  b.target_name = "\x1b]0;owned\x07\x1b[2J";
  std::vector<std::uint8_t> bytes;
  {
    std::array<std::uint8_t, 256> buf{};
    msp::Writer w(buf);
    b.encode(w);
    bytes.assign(w.written().begin(), w.written().end());
  }
  const auto back = msp::BoardInfo::decode(bytes);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->board_id, "SITL");
  EXPECT_EQ(back->target_name, "\\x1b]0;owned\\x07\\x1b[2J");
  const std::string names = "ARM;\x1b[31mANGLE;";
  const auto boxes = msp::BoxNames::decode(
      std::span(reinterpret_cast<const std::uint8_t*>(names.data()), names.size()));
  ASSERT_TRUE(boxes);
  ASSERT_EQ(boxes->names.size(), 2u);
  EXPECT_EQ(boxes->names[1], "\\x1b[31mANGLE");
}

TEST(Messages, BuildInfo) {
  const auto m = roundTrip(msp::BuildInfo{"Dec 13 2026", "07:21:22", "norevis"}, 26);
  EXPECT_EQ(m.git_revision, "norevis");
}

TEST(Messages, StatusBetaflightForm) {
  msp::Status s;
  s.cycle_time_us = 125;
  s.sensors = 0x21;
  s.mode_flags = 0x1;
  s.has_arming_flags = true;
  s.cpu_load_percent = 12;
  s.extra_mode_byte_count = 2;
  s.extra_mode_flags[0] = 0xAA;
  s.extra_mode_flags[1] = 0x55;
  s.arming_disable_flag_count = 30;
  s.arming_disable_flags = (1u << 9) | (1u << 29);
  s.rate_profile_count = 4;
  const auto back = roundTrip(s, 29);
  EXPECT_EQ(back.arming_disable_flags, s.arming_disable_flags);
  EXPECT_EQ(back.extra_mode_flags[1], 0x55);
}

TEST(Messages, StatusInavShortForm) {
  msp::Status s;
  s.cycle_time_us = 1000;
  s.sensors = 0x0F;
  const auto back = roundTrip(s, 11);
  EXPECT_FALSE(back.has_arming_flags);
  EXPECT_EQ(back.sensors, 0x0F);
}

TEST(Messages, StatusExKeepsProfileCounts) {
  msp::StatusEx s;
  s.has_arming_flags = true;
  s.pid_profile_count = 4;
  s.rate_profile = 2;
  s.arming_disable_flag_count = 30;
  const auto back = roundTrip(s, 27);
  EXPECT_EQ(back.pid_profile_count, 4);
  EXPECT_EQ(back.rate_profile, 2);
}

TEST(Messages, InavStatusFullArmingFlags) {
  msp::InavStatus s;
  s.arming_flags = (1u << 4) | (1u << 18) | (1u << 30);
  s.box_mode_bytes = {1, 0, 0, 0, 0, 0, 0, 0};
  const auto back = roundTrip(s, 13 + 8);
  EXPECT_EQ(back.arming_flags, s.arming_flags);
  EXPECT_EQ(back.box_mode_bytes.size(), 8u);
}

TEST(Messages, RawImu) {
  msp::RawImu m;
  m.acc = {1, -2, 2048};
  m.gyro = {-32768, 0, 32767};
  m.mag = {7, 8, 9};
  const auto back = roundTrip(m, 18);
  EXPECT_EQ(back.gyro[0], -32768);
  EXPECT_EQ(back.acc[2], 2048);
}

TEST(Messages, MotorAndRcCountChannels) {
  msp::Motor m;
  m.count = 8;
  m.value = {1000, 1100, 1200, 1300, 0, 0, 0, 0};
  EXPECT_EQ(roundTrip(m, 16).value[3], 1300);
  msp::Rc rc;
  rc.count = 16;
  rc.channel_us[3] = 1000;
  EXPECT_EQ(roundTrip(rc, 32).count, 16);
  EXPECT_FALSE(msp::Rc::decode(std::vector<std::uint8_t>{1, 2, 3}));
}

TEST(Messages, AttitudeAndAltitude) {
  EXPECT_EQ(roundTrip(msp::Attitude{-450, 123, 359}, 6).roll_decideg, -450);
  msp::Altitude a;
  a.altitude_cm = -120;
  a.vario_cmps = 33;
  EXPECT_FALSE(roundTrip(a, 6).has_baro_altitude);
  a.has_baro_altitude = true;
  a.baro_altitude_cm = 3001;
  EXPECT_EQ(roundTrip(a, 10).baro_altitude_cm, 3001);
}

TEST(Messages, RxMapBoxIdsBoxNames) {
  msp::RxMap map;
  map.count = 8;
  map.map = {0, 1, 3, 2, 4, 5, 6, 7};
  EXPECT_EQ(roundTrip(map, 8).map[2], 3);
  msp::BoxIds ids;
  ids.ids = {0, 1, 2, 27, 28};
  EXPECT_EQ(roundTrip(ids, 5).ids[3], 27);
  msp::BoxNames names;
  names.names = {"ARM", "ANGLE", "HORIZON"};
  EXPECT_EQ(roundTrip(names, 18).names[2], "HORIZON");
}

TEST(Messages, ModeRangesAndSteps) {
  EXPECT_EQ(msp::modeRangeStepFromUs(1700), 32);
  EXPECT_EQ(msp::modeRangeStepFromUs(2100), 48);
  EXPECT_EQ(msp::modeRangeUsFromStep(32), 1700);
  EXPECT_EQ(msp::modeRangeStepFromUs(500), 0);
  msp::ModeRanges r;
  r.ranges = {{0, 0, 32, 48}, {1, 1, 0, 0}};
  const auto back = roundTrip(r, 8);
  EXPECT_TRUE(back.ranges[0].enabled());
  EXPECT_FALSE(back.ranges[1].enabled());
  msp::SetModeRange s;
  s.slot = 0;
  s.range = {0, 0, 32, 48};
  EXPECT_EQ(roundTrip(s, 5).range.end_step, 48);
  s.has_link = true;
  s.linked_to = 3;
  EXPECT_EQ(roundTrip(s, 7).linked_to, 3);
}

TEST(Messages, SetRawRcLimitsChannels) {
  msp::SetRawRc rc;
  rc.count = 8;
  rc.channel_us = {1500, 1500, 1000, 1500, 1000, 1000, 1000, 1000};
  const auto back = roundTrip(rc, 16);
  EXPECT_EQ(back.channel_us[2], 1000);
  EXPECT_FALSE(msp::SetRawRc::decode(std::vector<std::uint8_t>(38, 0)));  // 19 channels
  EXPECT_FALSE(msp::SetRawRc::decode(std::vector<std::uint8_t>(3, 0)));
}

TEST(Messages, SetMotorRebootArmingDisabled) {
  msp::SetMotor m;
  m.value = {1500, 1500, 1100, 1500, 0, 0, 0, 0};
  EXPECT_EQ(roundTrip(m, 16).value[2], 1100);
  EXPECT_FALSE(roundTrip(msp::Reboot{}, 0).has_mode);
  EXPECT_EQ(roundTrip(msp::Reboot{true, 1}, 1).mode, 1);
  EXPECT_TRUE(roundTrip(msp::SetArmingDisabled{true, false, false}, 1).disable);
  EXPECT_TRUE(roundTrip(msp::SetArmingDisabled{false, true, true}, 2).runaway_takeoff_disable);
}

TEST(Messages, InavSettingsByName) {
  const auto r = roundTrip(msp::CommonSetting{"receiver_type"}, 14);
  EXPECT_EQ(r.name, "receiver_type");
  EXPECT_FALSE(msp::CommonSetting::decode(std::vector<std::uint8_t>{'a', 'b'}));  // no NUL
  const auto s = roundTrip(msp::SetCommonSetting{"receiver_type", {msp::kInavReceiverMsp}}, 15);
  EXPECT_EQ(s.value, (std::vector<std::uint8_t>{2}));
  EXPECT_FALSE(msp::SetCommonSetting::decode(std::vector<std::uint8_t>{'a', 0}));  // no value
}

TEST(Messages, SimulatorRequestFullFrameIs58Bytes) {
  msp::SimulatorRequest s;
  s.flags = msp::sim_flag::kEnable | msp::sim_flag::kUseImu | msp::sim_flag::kExtBatteryVoltage |
            msp::sim_flag::kExtendedFlags | msp::sim_flag::kGpsTimeout;
  s.acc_millig = {0, 0, 1000};
  s.gyro_dps_x16 = {16, -32, 48};
  s.baro_pa = 101325;
  s.mag = {16000, 0, 0};
  s.vbat_decivolt = 168;
  const auto bytes = bytesOf(s);
  ASSERT_EQ(bytes.size(), msp::SimulatorRequest::kFullSize);
  // fixed offsets of the 58-byte layout
  EXPECT_EQ(bytes[0], 2);
  EXPECT_EQ(bytes[32] | (bytes[33] << 8), 0);
  EXPECT_EQ(bytes[36] | (bytes[37] << 8), 1000);
  EXPECT_EQ(static_cast<std::int16_t>(bytes[40] | (bytes[41] << 8)), -32);
  EXPECT_EQ(bytes[54], 168);
  EXPECT_EQ(bytes[57], 0x01);  // flags2: GPS_TIMEOUT (bit 8)
  const auto back = msp::SimulatorRequest::decode(bytes);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->flags, s.flags);
  EXPECT_EQ(back->gyro_dps_x16[2], 48);
  EXPECT_EQ(back->baro_pa, 101325u);
  EXPECT_EQ(bytesOf(*back), bytes);
}

TEST(Messages, SimulatorRequestToggleAndVersionCheck) {
  const auto on = bytesOf(msp::SimulatorRequest::toggle(true));
  EXPECT_EQ(on, (std::vector<std::uint8_t>{0x02, 0x01}));
  const auto back = msp::SimulatorRequest::decode(on);
  ASSERT_TRUE(back);
  EXPECT_FALSE(back->has_sensor_data);
  EXPECT_EQ(back->flags, msp::sim_flag::kEnable);
  EXPECT_FALSE(msp::SimulatorRequest::decode(std::vector<std::uint8_t>{0x03, 0x01}));  // v3
  // flags that announce fields the payload does not hold
  auto cut = bytesOf(msp::SimulatorRequest{});
  cut[1] = msp::sim_flag::kEnable | msp::sim_flag::kExtBatteryVoltage;
  EXPECT_FALSE(msp::SimulatorRequest::decode(cut));
}

TEST(Messages, SimulatorReply) {
  msp::SimulatorReply r;
  r.stabilized = {10, -20, 30, -500};
  r.status = msp::SimulatorReply::kStatusArmed | 3;
  r.debug_value = -7;
  r.attitude_decideg = {15, -30, 3590};
  const auto bytes = bytesOf(r);
  EXPECT_EQ(bytes.size(), 20u);  // 19 fixed bytes and the "no OSD" marker
  const auto back = msp::SimulatorReply::decode(bytes);
  ASSERT_TRUE(back);
  EXPECT_TRUE(back->armed());
  EXPECT_EQ(back->stabilized[3], -500);
  EXPECT_EQ(back->attitude_decideg[2], 3590);
  EXPECT_EQ(back->osd_bytes, 1u);
  EXPECT_FALSE(msp::SimulatorReply::decode(std::vector<std::uint8_t>(18, 0)));
}

}  // namespace
