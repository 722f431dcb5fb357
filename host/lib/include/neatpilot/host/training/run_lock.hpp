// One train at a time per run directory: an exclusive flock on DIR/lock, held for the run, with
// the holder's PID in the file so that a second train can say who has it.
#pragma once

#include <string>

namespace host {

class RunLock {
 public:
  /// Takes the lock or throws std::runtime_error naming the directory and the holder's PID.
  explicit RunLock(const std::string& dir);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace host
