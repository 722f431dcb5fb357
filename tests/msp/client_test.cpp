#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <thread>

#include "capture.hpp"
#include "neatpilot/msp/client.hpp"
#include "neatpilot/msp/framing/decoder.hpp"
#include "neatpilot/msp/framing/encoder.hpp"
#include "neatpilot/msp/messages.hpp"
#include "neatpilot/msp/transport/memory_transport.hpp"
#include "replay_fc.hpp"

namespace {

// a client on one end of a memory pipe, the replayed Betaflight SITL on the other
class ClientOverPipe : public ::testing::Test {
 protected:
  void SetUp() override {
    pipe_ = msp::makeMemoryPipe();
    fc_ = std::make_unique<nptest::ReplayFc>(nptest::loadBetaflightCapture());
    device_ = std::thread([this] { fc_->serve(*pipe_.device, stop_); });
  }
  void TearDown() override {
    stop_ = true;
    device_.join();
  }
  msp::Client makeClient(msp::ClientOptions o = {}) { return msp::Client(*pipe_.host, o); }

  msp::MemoryPipe pipe_;
  std::unique_ptr<nptest::ReplayFc> fc_;
  std::atomic<bool> stop_{false};
  std::thread device_;
};

TEST_F(ClientOverPipe, TypedGetDecodesReplies) {
  auto client = makeClient();
  EXPECT_EQ(client.get<msp::ApiVersion>().minor, 49);
  EXPECT_EQ(client.get<msp::FcVariant>().code, "BTFL");
  EXPECT_EQ(client.get<msp::BoardInfo>().target_name, "SITL");
  const auto s = client.stats();
  EXPECT_EQ(s.requests, 3u);
  EXPECT_EQ(s.replies, 3u);
  EXPECT_EQ(s.timeouts, 0u);
  EXPECT_GT(s.rtt_max_ms, 0.0);
  EXPECT_LE(s.rtt_min_ms, s.rtt_median_ms);
  EXPECT_LE(s.rtt_median_ms, s.rtt_p99_ms);
}

TEST_F(ClientOverPipe, V2Framing) {
  auto client = makeClient({std::chrono::milliseconds(250), 0, msp::Version::V2});
  EXPECT_EQ(client.get<msp::Status>().arming_disable_flag_count, 30);
}

TEST_F(ClientOverPipe, RetriesAfterALostReply) {
  fc_->ignore_first = 1;
  auto client = makeClient({std::chrono::milliseconds(50), 2, msp::Version::V1});
  EXPECT_EQ(client.get<msp::FcVariant>().code, "BTFL");
  EXPECT_EQ(client.stats().retries, 1u);
  EXPECT_EQ(client.stats().timeouts, 1u);
  EXPECT_EQ(fc_->requests_seen, 2);
}

// An FC busy writing its flash answers a request late, and its retry too. The late duplicate
// must not answer the next request of the same command: here the settings "a" (1) and "b" (2)
// read one after the other, with the first reply 80 ms late on a 50 ms time-out.
TEST(ClientLateReplies, ALateReplyToARetriedRequestAnswersNothingElse) {
  auto pipe = msp::makeMemoryPipe();
  std::atomic<bool> stop{false};
  std::thread fc([&] {
    msp::Decoder decoder(msp::kMaxPayload);
    std::array<std::uint8_t, 512> in{}, out{};
    int seen = 0;
    while (!stop) {
      const auto n = pipe.device->read(in, std::chrono::milliseconds(10));
      std::size_t at = 0;
      while (at < n) {
        msp::DecodeEvent event;
        at += decoder.feed(std::span<const std::uint8_t>(in.data() + at, n - at), event);
        if (event != msp::DecodeEvent::Frame) continue;
        const auto& f = decoder.frame();
        const std::uint8_t value = f.payload.size() && f.payload[0] == 'a' ? 1 : 2;
        if (++seen == 1) std::this_thread::sleep_for(std::chrono::milliseconds(80));
        const std::uint8_t reply[] = {value};
        const auto size =
            msp::encodeFrameBytes({f.version, msp::Direction::Response, f.cmd, 0}, reply, out);
        pipe.device->write(std::span<const std::uint8_t>(out.data(), size));
      }
    }
  });
  msp::Client client(*pipe.host, {std::chrono::milliseconds(50), 2, msp::Version::V2});
  const auto read = [&](const char* name) {
    std::array<std::uint8_t, 16> buf;
    msp::Writer w(buf);
    msp::CommonSetting{name}.encode(w);
    const auto reply = client.request(msp::id::kCommonSetting, w.written());
    return reply.payload.size() == 1 ? int{reply.payload[0]} : -1;
  };
  EXPECT_EQ(read("a"), 1);
  EXPECT_EQ(read("b"), 2);
  EXPECT_EQ(read("a"), 1);
  EXPECT_GE(client.stats().retries, 1u);
  stop = true;
  fc.join();
}

TEST_F(ClientOverPipe, TimesOutAfterBoundedAttempts) {
  fc_->silent = true;
  auto client = makeClient({std::chrono::milliseconds(30), 2, msp::Version::V1});
  try {
    client.get<msp::ApiVersion>();
    FAIL() << "expected a timeout";
  } catch (const msp::ClientError& e) {
    EXPECT_EQ(e.kind(), msp::ClientError::Kind::Timeout);
    EXPECT_NE(std::string(e.what()).find("MSP_API_VERSION"), std::string::npos);
  }
  EXPECT_EQ(fc_->requests_seen, 3);
  EXPECT_EQ(client.stats().timeouts, 3u);
}

TEST_F(ClientOverPipe, AStopFlagEndsALongWaitSoon) {
  fc_->silent = true;
  std::atomic<bool> user_stop{false};
  msp::ClientOptions o{std::chrono::milliseconds(10000), 3, msp::Version::V1};
  o.stop = &user_stop;
  auto client = makeClient(o);
  std::thread press([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    user_stop = true;  // as the signal handler does, from elsewhere
  });
  try {
    // waited out, the 10 s time-out would end in Kind::Timeout and a retry, not Interrupted
    client.get<msp::ApiVersion>();
    ADD_FAILURE() << "expected the wait to be interrupted";
  } catch (const msp::ClientError& e) {
    EXPECT_EQ(e.kind(), msp::ClientError::Kind::Interrupted);
  }
  press.join();
  EXPECT_EQ(fc_->requests_seen, 1);  // no retry after a stop
  // shutting down watches no flag: its request gets its (short) timeout
  client.setWaits(std::chrono::milliseconds(30), 0, nullptr);
  try {
    client.get<msp::ApiVersion>();
    ADD_FAILURE() << "expected a timeout";
  } catch (const msp::ClientError& e) {
    EXPECT_EQ(e.kind(), msp::ClientError::Kind::Timeout);
  }
}

TEST_F(ClientOverPipe, ErrorReplyIsReportedNotRetried) {
  auto client = makeClient();
  const auto reply = client.request(230);
  EXPECT_EQ(reply.direction, msp::Direction::Error);
  EXPECT_EQ(client.stats().error_replies, 1u);
  EXPECT_THROW(client.get<msp::InavStatus>(), msp::ClientError);
  EXPECT_EQ(fc_->requests_seen, 2);
}

TEST_F(ClientOverPipe, FireAndForgetAcksAreDroppedByTheNextRequest) {
  auto client = makeClient();
  msp::SetRawRc rc;
  rc.count = 8;
  rc.channel_us = {1500, 1500, 1000, 1500, 1000, 1000, 1000, 1000};
  for (int i = 0; i < 5; ++i) client.post(rc);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(client.get<msp::FcVariant>().code, "BTFL");
  EXPECT_EQ(client.stats().unmatched_replies, 5u);
  EXPECT_EQ(client.stats().frames_sent, 6u);
}

TEST_F(ClientOverPipe, DisconnectSurfacesAsTransportError) {
  auto client = makeClient();
  EXPECT_EQ(client.get<msp::FcVariant>().code, "BTFL");
  pipe_.device->close();
  EXPECT_THROW(client.get<msp::FcVariant>(), msp::TransportError);
}

}  // namespace
