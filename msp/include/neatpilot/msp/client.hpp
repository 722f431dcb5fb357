// MSP client: request/response over one transport, with timeout, bounded retry and statistics.
//
// One request is outstanding at a time (the FC serves one command per serial task run, so
// pipelining only reorders latency). Replies that belong to no waiting request (late replies,
// acks of fire-and-forget sends) are counted and dropped. Not thread-safe: one client per port.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "neatpilot/msp/framing/decoder.hpp"
#include "neatpilot/msp/framing/encoder.hpp"
#include "neatpilot/msp/framing/reader_writer.hpp"
#include "neatpilot/msp/ids.hpp"
#include "neatpilot/msp/transport/transport.hpp"

namespace msp {

/// The FC did not answer in time (after all retries), or answered with an error frame.
class ClientError : public std::runtime_error {
 public:
  enum class Kind : std::uint8_t { Timeout, ErrorReply, BadPayload, Interrupted };
  ClientError(Kind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

/// Throws ClientError(Interrupted) naming `where` once `stop` (may be null) has turned true:
/// the one check every wait on an FC makes.
inline void throwIfStopped(const std::atomic<bool>* stop, const std::string& where) {
  if (stop && stop->load(std::memory_order_relaxed)) {
    throw ClientError(ClientError::Kind::Interrupted, where + ": stopped by the user");
  }
}

struct ClientOptions {
  std::chrono::milliseconds timeout{250};  // per attempt
  int retries = 2;                         // extra attempts after the first
  Version version = Version::V1;           // framing for ids that fit v1; v2 ids always use v2
  bool measure_rtt = true;                 // off for the in-process loopback: no clock reads
  /// When it turns true, a wait for a reply gives up within 50 ms with ClientError(Interrupted):
  /// Ctrl-C must not wait out a long timeout or a peer that never stops sending.
  const std::atomic<bool>* stop = nullptr;
};

struct ClientStats {
  std::uint64_t requests = 0;
  std::uint64_t replies = 0;
  std::uint64_t error_replies = 0;
  std::uint64_t timeouts = 0;  // attempts that got no reply
  std::uint64_t retries = 0;
  std::uint64_t unmatched_replies = 0;
  std::uint64_t frames_sent = 0;
  std::uint64_t bytes_sent = 0;
  std::uint64_t bytes_received = 0;
  DecoderStats decoder;
  double rtt_min_ms = 0;
  double rtt_max_ms = 0;
  double rtt_mean_ms = 0;
  /// Median and 99th percentile over the last kRttWindow round trips.
  double rtt_median_ms = 0;
  double rtt_p99_ms = 0;
};

/// A reply; the payload stays valid until the next call on the client.
struct Reply {
  Direction direction = Direction::Response;
  std::uint16_t cmd = 0;
  std::span<const std::uint8_t> payload;
};

class Client {
 public:
  static constexpr std::size_t kRttWindow = 1024;

  explicit Client(Transport& transport, ClientOptions options = {});

  /// Sends a request and waits for the reply with the same command. Throws ClientError(Timeout)
  /// after 1 + retries attempts; an error frame is returned as a Reply with Direction::Error.
  Reply request(std::uint16_t cmd, std::span<const std::uint8_t> payload = {});

  /// Sends without waiting. With v2 framing the FC is asked not to reply (INAV honours this);
  /// any reply that still arrives is dropped by the next request.
  void send(std::uint16_t cmd, std::span<const std::uint8_t> payload = {});

  /// Reads whatever has arrived without waiting, dropping stale replies (for fire-and-forget
  /// streams, so unread acks never pile up in the OS buffer).
  void drain();

  /// Typed request with an empty payload: get<Status>().
  template <class Msg>
  Msg get() {
    const Reply reply = checked(request(Msg::kId));
    auto msg = Msg::decode(reply.payload);
    if (!msg) throwBadPayload(Msg::kId, reply.payload.size());
    return *msg;
  }

  /// Typed command that the FC acknowledges; throws ClientError on an error frame.
  template <class Msg>
  void set(const Msg& msg) {
    std::array<std::uint8_t, 256> buf;
    Writer w(buf);
    msg.encode(w);
    checked(request(Msg::kId, w.written()));
  }

  /// Typed fire-and-forget send.
  template <class Msg>
  void post(const Msg& msg) {
    std::array<std::uint8_t, 256> buf;
    Writer w(buf);
    msg.encode(w);
    send(Msg::kId, w.written());
  }

  ClientStats stats() const;
  const ClientOptions& options() const { return options_; }
  Transport& transport() { return transport_; }
  /// Timeouts, retries and the stop flag for the requests from now on (the framing stays).
  void setWaits(std::chrono::milliseconds timeout, int retries, const std::atomic<bool>* stop) {
    options_.timeout = timeout;
    options_.retries = retries;
    options_.stop = stop;
  }

 private:
  Version versionFor(std::uint16_t cmd) const;
  void writeFrame(std::uint16_t cmd, std::span<const std::uint8_t> payload, std::uint8_t flags);
  /// Feeds received bytes until a reply for `cmd` completes or `timeout` passes (the clock is
  /// read only once nothing is waiting to be read).
  std::optional<Reply> awaitReply(std::uint16_t cmd, std::chrono::milliseconds timeout);
  Reply checked(const Reply& reply) const;
  /// After a retried request: reads and drops up to `owed` more replies to `cmd`.
  void discardOwedReplies(std::uint16_t cmd, int owed);
  [[noreturn]] void throwBadPayload(std::uint16_t cmd, std::size_t size) const;
  void recordRtt(double ms);

  Transport& transport_;
  ClientOptions options_;
  Decoder decoder_;
  ClientStats stats_{};
  double rtt_sum_ms_ = 0;
  std::array<double, kRttWindow> rtt_window_{};
  std::size_t rtt_count_ = 0;
  std::array<std::uint8_t, kMaxFrame> tx_{};
  std::array<std::uint8_t, 512> rx_{};
  std::size_t rx_len_ = 0;
  std::size_t rx_pos_ = 0;
  std::vector<std::uint8_t> retried_reply_;  // a retried request's reply, kept while draining
};

}  // namespace msp
