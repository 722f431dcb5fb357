// POSIX read and write loops shared by the transports that own a file descriptor.
#pragma once

#include <chrono>
#include <cstdint>
#include <span>
#include <string>

namespace msp::detail {

/// Writes every byte (waiting out EAGAIN up to 1 s); TransportError(Disconnected) when the
/// other side is gone. `hint` is appended to that message.
void writeAll(int fd, std::span<const std::uint8_t> bytes, const std::string& name,
              const char* hint = "");

/// Waits up to `timeout` for input and reads what is there: 0 on timeout, TransportError
/// (Disconnected) on end of file, EIO or a hang-up.
std::size_t readSome(int fd, std::span<std::uint8_t> out, std::chrono::microseconds timeout,
                     const std::string& name);

}  // namespace msp::detail
