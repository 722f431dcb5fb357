// A SITL firmware that neatpilot starts and stops itself (sitl.binary, --sitl-binary, or the
// environment's NEATPILOT_BETAFLIGHT_SITL / NEATPILOT_INAV_SITL): the binary runs in a fresh
// working directory of its own (a fresh eeprom), its ports are waited for, and the process is
// stopped on every way out, also when neatpilot itself is killed (the child's death signal).
#pragma once

#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/host/fc/fc_settings.hpp"

namespace host {

struct ManagedSitlOptions {
  FcAddress::Kind kind = FcAddress::Kind::BetaflightSitl;  // or InavSitl
  std::string binary;
  /// Keep the eeprom between runs in one directory per firmware (under ~/.local/state) instead
  /// of a fresh one each time.
  bool keep_eeprom = false;
  /// How long a started SITL may take to open its ports: a fresh Betaflight eeprom is written
  /// word by word with a line of log each, which took more than 15 s on a loaded machine. A
  /// SITL that ends before is reported at once.
  double start_timeout_s = 60;
  /// Set when the user interrupted: the directory then goes even if an error is unwinding.
  const std::atomic<bool>* stop = nullptr;
};

/// The SITL binary to start for `address`: sitl.binary, else the environment variable of its
/// firmware; none for other backends or a SITL on another host.
std::optional<ManagedSitlOptions> managedSitlFor(const FcAddress& address,
                                                 const FcSettings& settings,
                                                 const std::atomic<bool>* stop = nullptr);

/// What listens on a local port: "pid 123 (betaflight_SITL)", or empty when nothing does.
std::string portHolder(std::uint16_t port, bool udp);

class ManagedSitl {
 public:
  /// Starts the binary and waits until its MSP port accepts. Throws UsageError for a binary that
  /// is missing or a port another process holds (named), std::runtime_error when the process
  /// ends or does not open its ports in time (with its log's last lines).
  explicit ManagedSitl(const ManagedSitlOptions& options);
  ~ManagedSitl();
  ManagedSitl(const ManagedSitl&) = delete;
  ManagedSitl& operator=(const ManagedSitl&) = delete;

  /// Keeps the working directory and its log after the process ends (a failed flight; an error
  /// that unwinds past it keeps them too, unless the user interrupted).
  void keepLog() { keep_ = true; }

  /// Stops the process and starts the binary again in the same directory (its eeprom kept),
  /// waiting for its ports as the constructor does.
  void restart();

 private:
  void launch();
  void keepDirectory();  // marked, so that no later run's clean-up removes it
  void stop() noexcept;
  std::string logTail() const;

  ManagedSitlOptions options_;
  std::string dir_, log_;
  bool temporary_dir_ = true, keep_ = false;
  pid_t pid_ = -1;
};

}  // namespace host
