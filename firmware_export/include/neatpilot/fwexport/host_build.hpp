// The generated C compiled for this machine with the system C compiler and loaded: the
// reference the test vectors are made from, and what the virtual FC runs on board.
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace fwexport {

class BuildError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class HostBuild {
 public:
  /// Compiles DIR/<prefix>_net.c with $CC (one program name, default cc; run without a shell)
  /// and the strict C99 flags into
  /// DIR/build/lib<prefix>_net.so and loads it. Throws BuildError with the compiler's output.
  static HostBuild compile(const std::string& dir, const std::string& prefix);
  HostBuild(HostBuild&& o) noexcept;
  HostBuild& operator=(HostBuild&&) = delete;
  HostBuild(const HostBuild&) = delete;
  ~HostBuild();

  void reset();
  void step(std::span<const std::int16_t> in, std::span<std::int16_t> rc_us);
  int inputs() const { return inputs_; }

 private:
  HostBuild() = default;
  void* handle_ = nullptr;
  void (*reset_)(void*) = nullptr;
  void (*step_)(void*, const std::int16_t*, std::int16_t*) = nullptr;
  std::vector<std::uint8_t> state_;
  int inputs_ = 0;
};

/// The strict flags the generated code must compile with.
inline const std::vector<std::string>& strictCFlags() {
  static const std::vector<std::string> flags{"-std=c99", "-Wall", "-Wextra", "-Werror",
                                              "-pedantic"};
  return flags;
}

}  // namespace fwexport
