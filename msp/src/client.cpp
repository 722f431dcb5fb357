#include "neatpilot/msp/client.hpp"

#include <algorithm>
#include <vector>

namespace msp {

Client::Client(Transport& transport, ClientOptions options)
    : transport_(transport), options_(options), decoder_(kMaxPayload) {
  retried_reply_.reserve(kMaxPayload);  // a retry on the flight's path allocates nothing
}

Version Client::versionFor(std::uint16_t cmd) const {
  if (cmd >= kV2OverV1Cmd)
    return options_.version == Version::V2OverV1 ? Version::V2OverV1 : Version::V2;
  return options_.version;
}

void Client::writeFrame(std::uint16_t cmd, std::span<const std::uint8_t> payload,
                        std::uint8_t flags) {
  const FrameHeader header{versionFor(cmd), Direction::Request, cmd, flags};
  const auto n = encodeFrame(header, payload, tx_);
  if (!n) {
    throw std::invalid_argument(std::string(id::name(cmd)) + ": payload of " +
                                std::to_string(payload.size()) + " bytes does not fit a request");
  }
  transport_.write(std::span<const std::uint8_t>(tx_.data(), *n));
  ++stats_.frames_sent;
  stats_.bytes_sent += *n;
}

std::optional<Reply> Client::awaitReply(std::uint16_t cmd, std::chrono::milliseconds timeout) {
  std::optional<std::chrono::steady_clock::time_point> deadline;
  bool first_read = true;
  for (;;) {
    while (rx_pos_ < rx_len_) {
      DecodeEvent event;
      rx_pos_ += decoder_.feed(
          std::span<const std::uint8_t>(rx_.data() + rx_pos_, rx_len_ - rx_pos_), event);
      if (event != DecodeEvent::Frame) continue;
      const FrameView& f = decoder_.frame();
      if (f.direction == Direction::Request) continue;  // our own echo on a loop-back line
      if (f.cmd != cmd) {
        ++stats_.unmatched_replies;
        continue;
      }
      return Reply{f.direction, f.cmd, f.payload};
    }
    // the first read takes what is already there without waiting (no clock read when the reply
    // is in it); the timeout runs from the second on, whether the first brought bytes or not, so
    // that a peer that never stops sending cannot hold the wait open
    std::chrono::microseconds wait{0};
    if (!first_read) {
      if (options_.stop) throwIfStopped(options_.stop, transport_.describe());
      const auto now = std::chrono::steady_clock::now();
      if (!deadline) deadline = now + timeout;
      if (now >= *deadline) return std::nullopt;
      wait = std::chrono::duration_cast<std::chrono::microseconds>(*deadline - now);
      // a signal may land on another thread and leave this read asleep: look again soon
      if (options_.stop) wait = std::min(wait, std::chrono::microseconds(50000));
    }
    first_read = false;
    rx_len_ = transport_.read(rx_, wait);
    rx_pos_ = 0;
    stats_.bytes_received += rx_len_;
  }
}

Reply Client::request(std::uint16_t cmd, std::span<const std::uint8_t> payload) {
  ++stats_.requests;
  for (int attempt = 0; attempt <= options_.retries; ++attempt) {
    if (attempt > 0) ++stats_.retries;
    std::chrono::steady_clock::time_point start{};
    if (options_.measure_rtt) start = std::chrono::steady_clock::now();
    writeFrame(cmd, payload, 0);
    if (auto reply = awaitReply(cmd, options_.timeout)) {
      if (options_.measure_rtt) {
        const std::chrono::duration<double, std::milli> rtt =
            std::chrono::steady_clock::now() - start;
        recordRtt(rtt.count());
      }
      ++stats_.replies;
      if (reply->direction == Direction::Error) ++stats_.error_replies;
      if (attempt > 0) {
        // MSP carries no sequence number: the reply may answer an earlier attempt, and that
        // attempt's or this one's may still come. An FC answers in order, so the replies still
        // owed to this request come before any to the next one: wait for them here, or they
        // would answer the next request of the same command (a late reply taken as a refusal,
        // or with equal lengths as a wrong value). Only after a retry, so a clean link pays
        // nothing. The payload is copied out first: discarding reuses the decoder's buffer.
        retried_reply_.assign(reply->payload.begin(), reply->payload.end());
        const Reply kept{reply->direction, reply->cmd, retried_reply_};
        discardOwedReplies(cmd, attempt);
        return kept;
      }
      return *reply;
    }
    ++stats_.timeouts;
  }
  throw ClientError(ClientError::Kind::Timeout,
                    transport_.describe() + ": no reply to " + std::string(id::name(cmd)) +
                        " within " + std::to_string(options_.timeout.count()) + " ms (" +
                        std::to_string(options_.retries + 1) + " attempts)");
}

void Client::discardOwedReplies(std::uint16_t cmd, int owed) {
  for (; owed > 0; --owed) {
    if (!awaitReply(cmd, options_.timeout)) return;  // lost on the way: nothing more will come
    ++stats_.unmatched_replies;
  }
}

void Client::send(std::uint16_t cmd, std::span<const std::uint8_t> payload) {
  const Version v = versionFor(cmd);
  const bool v2 = v == Version::V2 || v == Version::V2OverV1;
  writeFrame(cmd, payload, v2 ? kFlagDontReply : 0);
}

void Client::drain() {
  // a bounded number of reads: a peer that never stops sending must not keep us here
  for (int reads = 0; reads < 16; ++reads) {
    while (rx_pos_ < rx_len_) {
      DecodeEvent event;
      rx_pos_ += decoder_.feed(
          std::span<const std::uint8_t>(rx_.data() + rx_pos_, rx_len_ - rx_pos_), event);
      if (event == DecodeEvent::Frame) ++stats_.unmatched_replies;
    }
    rx_len_ = transport_.read(rx_, std::chrono::microseconds(0));
    rx_pos_ = 0;
    stats_.bytes_received += rx_len_;
    if (rx_len_ == 0) return;
  }
}

Reply Client::checked(const Reply& reply) const {
  if (reply.direction == Direction::Error) {
    throw ClientError(ClientError::Kind::ErrorReply,
                      transport_.describe() + ": the FC rejected " +
                          std::string(id::name(reply.cmd)) +
                          " (error reply: unsupported here or refused)");
  }
  return reply;
}

void Client::throwBadPayload(std::uint16_t cmd, std::size_t size) const {
  throw ClientError(ClientError::Kind::BadPayload,
                    transport_.describe() + ": " + std::string(id::name(cmd)) + " reply of " +
                        std::to_string(size) + " bytes does not decode");
}

void Client::recordRtt(double ms) {
  if (rtt_count_ == 0) {
    stats_.rtt_min_ms = stats_.rtt_max_ms = ms;
  } else {
    stats_.rtt_min_ms = std::min(stats_.rtt_min_ms, ms);
    stats_.rtt_max_ms = std::max(stats_.rtt_max_ms, ms);
  }
  rtt_window_[rtt_count_ % kRttWindow] = ms;
  ++rtt_count_;
  rtt_sum_ms_ += ms;
}

ClientStats Client::stats() const {
  ClientStats s = stats_;
  s.decoder = decoder_.stats();
  if (rtt_count_ > 0) {
    s.rtt_mean_ms = rtt_sum_ms_ / static_cast<double>(rtt_count_);
    const std::size_t n = std::min(rtt_count_, kRttWindow);
    std::vector<double> sorted(rtt_window_.begin(), rtt_window_.begin() + static_cast<long>(n));
    std::sort(sorted.begin(), sorted.end());
    s.rtt_median_ms = sorted[n / 2];
    s.rtt_p99_ms = sorted[std::min(n - 1, (n * 99) / 100)];
  }
  return s;
}

}  // namespace msp
