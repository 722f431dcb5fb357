// A one-node Slurm cluster in a test's temporary directory: munged with a key of its own,
// slurmctld and slurmd on free ports, as Debian's slurmctld, slurmd and munge packages install
// them. SLURM_CONF names its configuration while it runs; every daemon stops with it.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "run_process.hpp"

namespace nptest {

class OneNodeSlurm {
 public:
  /// Empty when a cluster can start here, else why not (a skip reason).
  static std::string whyNot();
  /// Starts the daemons and waits until the node takes jobs; throws std::runtime_error with
  /// the daemons' logs otherwise.
  explicit OneNodeSlurm(const std::filesystem::path& dir);
  ~OneNodeSlurm();
  OneNodeSlurm(const OneNodeSlurm&) = delete;
  OneNodeSlurm& operator=(const OneNodeSlurm&) = delete;
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::unique_ptr<BackgroundProcess> munged_, slurmctld_, slurmd_;
};

}  // namespace nptest
