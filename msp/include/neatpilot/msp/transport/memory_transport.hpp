// In-memory pipe pair: two connected endpoints for tests and the in-process loopback.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <vector>

#include "neatpilot/msp/transport/transport.hpp"

namespace msp {

namespace detail {
/// Fixed-capacity byte ring shared by two endpoints; allocated once.
struct ByteRing {
  explicit ByteRing(std::size_t capacity) : data(capacity) {}
  std::mutex mutex;
  std::condition_variable readable;
  std::vector<std::uint8_t> data;
  std::size_t head = 0;  // next byte to read
  std::size_t size = 0;
  bool writer_closed = false;
};
}  // namespace detail

class MemoryEndpoint final : public Transport {
 public:
  MemoryEndpoint(std::shared_ptr<detail::ByteRing> in, std::shared_ptr<detail::ByteRing> out);
  ~MemoryEndpoint() override;
  MemoryEndpoint(const MemoryEndpoint&) = delete;
  MemoryEndpoint& operator=(const MemoryEndpoint&) = delete;

  /// Throws TransportError(Io) when the peer's ring is full (it is not reading).
  void write(std::span<const std::uint8_t> bytes) override;
  std::size_t read(std::span<std::uint8_t> out, std::chrono::microseconds timeout) override;
  std::string describe() const override { return "memory"; }
  /// Simulates unplugging: the peer's reads fail with Disconnected once drained.
  void close();
  /// Bytes waiting to be read on this side.
  std::size_t available() const;

 private:
  std::shared_ptr<detail::ByteRing> in_;
  std::shared_ptr<detail::ByteRing> out_;
};

struct MemoryPipe {
  std::unique_ptr<MemoryEndpoint> host;
  std::unique_ptr<MemoryEndpoint> device;
};

/// Two connected endpoints; each direction buffers up to `capacity` bytes.
MemoryPipe makeMemoryPipe(std::size_t capacity = 64 * 1024);

}  // namespace msp
