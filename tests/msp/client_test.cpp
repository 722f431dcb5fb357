#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "capture.hpp"
#include "neatpilot/msp/client.hpp"
#include "neatpilot/msp/memory_transport.hpp"
#include "neatpilot/msp/messages.hpp"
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

TEST_F(ClientOverPipe, TimesOutAfterBoundedAttempts) {
  fc_->silent = true;
  auto client = makeClient({std::chrono::milliseconds(30), 2, msp::Version::V1});
  const auto start = std::chrono::steady_clock::now();
  try {
    client.get<msp::ApiVersion>();
    FAIL() << "expected a timeout";
  } catch (const msp::ClientError& e) {
    EXPECT_EQ(e.kind(), msp::ClientError::Kind::Timeout);
    EXPECT_NE(std::string(e.what()).find("MSP_API_VERSION"), std::string::npos);
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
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
  const auto start = std::chrono::steady_clock::now();
  try {
    client.get<msp::ApiVersion>();
    ADD_FAILURE() << "expected the wait to be interrupted";
  } catch (const msp::ClientError& e) {
    EXPECT_EQ(e.kind(), msp::ClientError::Kind::Interrupted);
  }
  press.join();
  const auto took = std::chrono::steady_clock::now() - start;
  EXPECT_LT(took, std::chrono::milliseconds(200 + 300));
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
