// Decodes what Betaflight SITL really sent (tests/testdata/betaflight_sitl_msp_capture.txt) and
// checks that neatpilot's encoder produces the very request bytes that were sent to it.
#include <gtest/gtest.h>

#include <array>

#include "capture.hpp"
#include "neatpilot/msp/fc_flags.hpp"
#include "neatpilot/msp/framing/decoder.hpp"
#include "neatpilot/msp/framing/encoder.hpp"
#include "neatpilot/msp/messages.hpp"

namespace {

using nptest::findExchange;

class Capture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    all_ = new std::vector<nptest::CapturedExchange>(nptest::loadBetaflightCapture());
  }
  static void TearDownTestSuite() { delete all_; }

  // the single frame of an exchange's reply
  static msp::FrameView reply(const std::string& name) {
    static msp::Decoder d;  // each test uses the frame before asking for the next
    const auto& rx = findExchange(*all_, name).rx;
    std::optional<msp::FrameView> got;
    for (auto b : rx) {
      if (d.feed(b) == msp::DecodeEvent::Frame) got = d.frame();
    }
    EXPECT_TRUE(got.has_value()) << name;
    return got.value_or(msp::FrameView{});
  }

  template <class Msg>
  static Msg decoded(const std::string& name) {
    const auto f = reply(name);
    EXPECT_EQ(f.cmd, Msg::kId) << name;
    auto m = Msg::decode(f.payload);
    EXPECT_TRUE(m.has_value()) << name;
    return m.value_or(Msg{});
  }

  template <class Msg>
  static std::vector<std::uint8_t> requestFrame(const Msg& m, msp::Version v = msp::Version::V1) {
    std::array<std::uint8_t, 256> payload{};
    msp::Writer w(payload);
    m.encode(w);
    std::array<std::uint8_t, 300> out{};
    const auto n = msp::encodeFrame({v, msp::Direction::Request, Msg::kId, 0}, w.written(), out);
    return {out.begin(), out.begin() + static_cast<long>(n.value())};
  }

  static std::vector<nptest::CapturedExchange>* all_;
};
std::vector<nptest::CapturedExchange>* Capture::all_ = nullptr;

TEST_F(Capture, HasAllExchanges) {
  EXPECT_EQ(all_->size(), 26u);
}

TEST_F(Capture, Identification) {
  const auto api = decoded<msp::ApiVersion>("MSP_API_VERSION v1");
  EXPECT_EQ(api.major, 1);
  EXPECT_EQ(api.minor, 49);
  EXPECT_EQ(decoded<msp::FcVariant>("MSP_FC_VARIANT v1").code, "BTFL");
  const auto ver = decoded<msp::FcVersion>("MSP_FC_VERSION v1");
  EXPECT_TRUE(ver.isCalendarVersion());
  EXPECT_EQ(ver.major, 26);
  EXPECT_EQ(ver.minor, 12);
  EXPECT_EQ(ver.toString(), "2026.12.0-alpha");
  const auto board = decoded<msp::BoardInfo>("MSP_BOARD_INFO v1");
  EXPECT_EQ(board.board_id, "SITL");
  EXPECT_EQ(board.target_name, "SITL");
  EXPECT_TRUE(board.has_details);
  EXPECT_EQ(board.gyro_rate_hz, 1000);
  const auto build = decoded<msp::BuildInfo>("MSP_BUILD_INFO v1");
  EXPECT_EQ(build.date, "Dec 13 2026");
  EXPECT_EQ(build.git_revision, "norevis");
}

TEST_F(Capture, StatusAndStatusEx) {
  const auto s = decoded<msp::Status>("MSP_STATUS v1");
  EXPECT_TRUE(s.has_arming_flags);
  EXPECT_EQ(s.cycle_time_us, 969);
  EXPECT_EQ(s.arming_disable_flag_count, 30);
  EXPECT_EQ(s.arming_disable_flags, 0u);
  EXPECT_EQ(msp::sensorNames(msp::FcFamily::Betaflight, s.sensors),
            (std::vector<std::string>{"ACC", "BARO", "MAG", "GPS", "GYRO"}));
  EXPECT_EQ(s.rate_profile_count, 4);
  EXPECT_EQ(s.battery_profile_count, 3);
  const auto ex = decoded<msp::StatusEx>("MSP_STATUS_EX v1");
  EXPECT_EQ(ex.pid_profile_count, 4);
  EXPECT_EQ(ex.rate_profile, 0);
  const auto v2 = decoded<msp::Status>("MSP_STATUS v2 native");
  EXPECT_EQ(v2.arming_disable_flag_count, 30);
}

TEST_F(Capture, SensorsAndOutputs) {
  const auto imu = decoded<msp::RawImu>("MSP_RAW_IMU v1");
  EXPECT_EQ(imu.mag[0], 2047);  // SITL's virtual magnetometer: north component
  EXPECT_LT(imu.mag[2], 0);
  const auto motor = decoded<msp::Motor>("MSP_MOTOR v1");
  EXPECT_EQ(motor.count, 8);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(motor.value[static_cast<std::size_t>(i)], 1000);
  EXPECT_EQ(motor.value[4], 0);
  const auto rc = decoded<msp::Rc>("MSP_RC v1");
  EXPECT_EQ(rc.count, 16);
  EXPECT_EQ(rc.channel_us[0], 1500);  // roll
  EXPECT_EQ(rc.channel_us[3], 1000);  // throttle, internal order R P Y T
  const auto att = decoded<msp::Attitude>("MSP_ATTITUDE v1");
  EXPECT_EQ(att.roll_decideg, 0);
  const auto alt = decoded<msp::Altitude>("MSP_ALTITUDE v1");
  EXPECT_EQ(alt.altitude_cm, 3001);
}

TEST_F(Capture, ReceiverAndModes) {
  const auto map = decoded<msp::RxMap>("MSP_RX_MAP v1");
  EXPECT_EQ(map.count, 8);
  // AETR: roll on 0, pitch on 1, yaw on 3, throttle on 2
  EXPECT_EQ(map.map[2], 3);
  EXPECT_EQ(map.map[3], 2);
  const auto ids = decoded<msp::BoxIds>("MSP_BOXIDS v1");
  ASSERT_FALSE(ids.ids.empty());
  EXPECT_EQ(ids.ids[0], 0);  // ARM
  const auto ranges = decoded<msp::ModeRanges>("MSP_MODE_RANGES v1");
  EXPECT_EQ(ranges.ranges.size(), 20u);
}

TEST_F(Capture, JumboBoxNames) {
  const auto f = reply("MSP_BOXNAMES v1 (long reply)");
  EXPECT_EQ(f.version, msp::Version::V1Jumbo);
  EXPECT_EQ(f.payload.size(), 287u);
  const auto names = msp::BoxNames::decode(f.payload);
  ASSERT_TRUE(names);
  EXPECT_EQ(names->names.front(), "ARM");
  EXPECT_EQ(names->names.back(), "WP CAPTURE");
  EXPECT_EQ(names->names.size(), decoded<msp::BoxIds>("MSP_BOXIDS v1").ids.size());
}

TEST_F(Capture, AcksAndErrorReplies) {
  EXPECT_EQ(reply("MSP_SET_MODE_RANGE v1 slot0 ARM AUX1 1700-2100").payload.size(), 0u);
  EXPECT_EQ(reply("MSP_SET_RAW_RC v1 8ch AETR").direction, msp::Direction::Response);
  const auto e1 = reply("unknown command 230 v1 (expect error reply)");
  EXPECT_EQ(e1.direction, msp::Direction::Error);
  EXPECT_EQ(e1.cmd, 230);
  const auto e2 = reply("unknown command 0x3FFF v2 native (expect error reply)");
  EXPECT_EQ(e2.direction, msp::Direction::Error);
  EXPECT_EQ(e2.version, msp::Version::V2);
}

TEST_F(Capture, EncoderReproducesTheRequestsSent) {
  msp::SetModeRange arm;
  arm.slot = 0;
  arm.range = {0, 0, msp::modeRangeStepFromUs(1700), msp::modeRangeStepFromUs(2100)};
  arm.has_link = true;
  EXPECT_EQ(requestFrame(arm),
            findExchange(*all_, "MSP_SET_MODE_RANGE v1 slot0 ARM AUX1 1700-2100").tx);

  msp::SetRawRc rc;
  rc.count = 8;
  rc.channel_us = {1500, 1500, 1000, 1500, 1000, 1000, 1000, 1000};
  EXPECT_EQ(requestFrame(rc), findExchange(*all_, "MSP_SET_RAW_RC v1 8ch AETR").tx);

  EXPECT_EQ(requestFrame(msp::Reboot{}), nptest::fromHex("244D3C004444"));
  std::array<std::uint8_t, 16> out{};
  auto n =
      msp::encodeFrame({msp::Version::V2, msp::Direction::Request, msp::id::kStatus, 0}, {}, out);
  EXPECT_EQ(std::vector<std::uint8_t>(out.begin(), out.begin() + static_cast<long>(*n)),
            findExchange(*all_, "MSP_STATUS v2 native").tx);
}

TEST_F(Capture, BadChecksumRequestIsRejectedLikeTheFirmwareDoes) {
  const auto& e = findExchange(*all_, "MSP_API_VERSION v1 with bad checksum (expect no reply)");
  EXPECT_TRUE(e.rx.empty());
  msp::Decoder d(msp::kFcMaxRequestPayload);
  for (auto b : e.tx) EXPECT_NE(d.feed(b), msp::DecodeEvent::Frame);
  EXPECT_EQ(d.stats().checksum_errors, 1u);
}

TEST_F(Capture, TwoRequestsInOneWriteAndLeadingGarbage) {
  msp::Decoder d(msp::kFcMaxRequestPayload);
  int frames = 0;
  for (auto b :
       findExchange(*all_, "two requests in one write: MSP_API_VERSION + MSP_FC_VARIANT v1").tx) {
    frames += d.feed(b) == msp::DecodeEvent::Frame;
  }
  EXPECT_EQ(frames, 2);
  frames = 0;
  for (auto b :
       findExchange(
           *all_,
           "garbage then MSP_FC_VARIANT v1 (leading non-$ bytes are skipped, no reboot char)")
           .tx) {
    frames += d.feed(b) == msp::DecodeEvent::Frame;
  }
  EXPECT_EQ(frames, 1);
  EXPECT_EQ(d.stats().skipped_bytes, 3u);
}

TEST_F(Capture, EveryReplyDecodesWithoutErrors) {
  msp::Decoder d;
  std::size_t frames = 0;
  for (const auto& e : *all_) {
    for (auto b : e.rx) frames += d.feed(b) == msp::DecodeEvent::Frame;
  }
  EXPECT_EQ(frames, 26u);  // one per exchange, two for the double request, none for the bad one
  EXPECT_EQ(d.stats().checksum_errors, 0u);
  EXPECT_EQ(d.stats().skipped_bytes, 0u);
}

}  // namespace
