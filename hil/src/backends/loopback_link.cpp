#include "neatpilot/hil/backends/loopback_link.hpp"

#include <algorithm>
#include <cstring>

namespace hil {

void LoopbackLink::ReplyQueue::write(std::span<const std::uint8_t> bytes) {
  if (head_ == tail_) head_ = tail_ = 0;
  if (bytes.size() > buf_.size() - tail_) {
    // compact: move the unread bytes to the front
    std::memmove(buf_.data(), buf_.data() + head_, tail_ - head_);
    tail_ -= head_;
    head_ = 0;
  }
  if (bytes.size() > buf_.size() - tail_) {
    throw msp::TransportError(msp::TransportErrorKind::Io,
                              "loopback: host is not reading the FC's replies");
  }
  std::memcpy(buf_.data() + tail_, bytes.data(), bytes.size());
  tail_ += bytes.size();
}

std::size_t LoopbackLink::ReplyQueue::take(std::span<std::uint8_t> out) {
  const std::size_t n = std::min(out.size(), tail_ - head_);
  std::memcpy(out.data(), buf_.data() + head_, n);
  head_ += n;
  return n;
}

}  // namespace hil
