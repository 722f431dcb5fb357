#include "vfc_device.hpp"

#include <chrono>
#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

namespace nptest {

VfcDevice::VfcDevice(const std::vector<std::string>& argv, const std::string& working_dir,
                     const std::string& log_path)
    : log_(log_path), proc_(std::make_unique<BackgroundProcess>(argv, working_dir, log_path)) {
  for (int i = 0; i < 500 && path_.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::ifstream in(log_);
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("/dev/pts/", 0) == 0) path_ = line;
    }
  }
}

long VfcDevice::stopAndCountFrames() {
  proc_->signal(SIGINT);
  if (proc_->waitExit(10) < 0) return -1;
  std::ifstream in(log_);
  std::stringstream text;
  text << in.rdbuf();
  const std::string log = text.str();
  const auto at = log.rfind(" MSP_SIMULATOR frames");
  if (at == std::string::npos) return -1;
  const auto begin = log.rfind(' ', at - 1) + 1;
  return std::stol(log.substr(begin, at - begin));
}

}  // namespace nptest
