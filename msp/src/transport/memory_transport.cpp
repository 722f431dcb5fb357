#include "neatpilot/msp/transport/memory_transport.hpp"

#include <algorithm>

namespace msp {

MemoryEndpoint::MemoryEndpoint(std::shared_ptr<detail::ByteRing> in,
                               std::shared_ptr<detail::ByteRing> out)
    : in_(std::move(in)), out_(std::move(out)) {}

MemoryEndpoint::~MemoryEndpoint() {
  close();
}

void MemoryEndpoint::write(std::span<const std::uint8_t> bytes) {
  auto& ring = *out_;
  {
    std::lock_guard lock(ring.mutex);
    if (ring.writer_closed)
      throw TransportError(TransportErrorKind::Disconnected, "memory pipe closed");
    const std::size_t capacity = ring.data.size();
    if (bytes.size() > capacity - ring.size) {
      throw TransportError(TransportErrorKind::Io, "memory pipe full: the peer is not reading");
    }
    std::size_t tail = (ring.head + ring.size) % capacity;
    for (auto b : bytes) {
      ring.data[tail] = b;
      tail = (tail + 1 == capacity) ? 0 : tail + 1;
    }
    ring.size += bytes.size();
  }
  ring.readable.notify_all();
}

std::size_t MemoryEndpoint::read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) {
  auto& ring = *in_;
  std::unique_lock lock(ring.mutex);
  if (ring.size == 0 && !ring.writer_closed && timeout.count() > 0) {
    ring.readable.wait_for(lock, timeout, [&] { return ring.size > 0 || ring.writer_closed; });
  }
  if (ring.size == 0) {
    if (ring.writer_closed) {
      throw TransportError(TransportErrorKind::Disconnected, "memory pipe: peer closed");
    }
    return 0;
  }
  const std::size_t capacity = ring.data.size();
  const std::size_t n = std::min(out.size(), ring.size);
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = ring.data[ring.head];
    ring.head = (ring.head + 1 == capacity) ? 0 : ring.head + 1;
  }
  ring.size -= n;
  return n;
}

void MemoryEndpoint::close() {
  if (!out_) return;
  {
    std::lock_guard lock(out_->mutex);
    out_->writer_closed = true;
  }
  out_->readable.notify_all();
}

std::size_t MemoryEndpoint::available() const {
  std::lock_guard lock(in_->mutex);
  return in_->size;
}

MemoryPipe makeMemoryPipe(std::size_t capacity) {
  auto to_device = std::make_shared<detail::ByteRing>(capacity);
  auto to_host = std::make_shared<detail::ByteRing>(capacity);
  MemoryPipe pipe;
  pipe.host = std::make_unique<MemoryEndpoint>(to_host, to_device);
  pipe.device = std::make_unique<MemoryEndpoint>(to_device, to_host);
  return pipe;
}

}  // namespace msp
