// `neatpilot vfc --pty` as a second process for tests: started, its pty path read from its log,
// stopped on destruction (or by stopAndCountFrames, which reads its closing statistics).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "run_process.hpp"

namespace nptest {

class VfcDevice {
 public:
  /// `argv`: the neatpilot executable, "vfc", "--pty" and any further options.
  VfcDevice(const std::vector<std::string>& argv, const std::string& working_dir,
            const std::string& log_path);
  /// Empty when the device printed no pty path within 5 s.
  const std::string& path() const { return path_; }
  std::string fc() const { return "serial:" + path_; }
  BackgroundProcess& process() { return *proc_; }
  /// Interrupts the device and returns the MSP_SIMULATOR frames it says it served (-1: it did
  /// not end or say).
  long stopAndCountFrames();

 private:
  std::string log_, path_;
  std::unique_ptr<BackgroundProcess> proc_;
};

}  // namespace nptest
