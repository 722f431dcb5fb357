#include "neatpilot/host/benchmarks/machine_info.hpp"

#include <fstream>
#include <string>
#include <thread>

namespace host {

nlohmann::json machineInfo() {
  std::string cpu = "unknown";
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  }
#if defined(__clang__)
  const std::string compiler = "clang " __clang_version__;
#elif defined(__GNUC__)
  const std::string compiler = "gcc " __VERSION__;
#else
  const std::string compiler = "unknown";
#endif
#ifdef NDEBUG
  const char* build = "optimised";
#else
  const char* build = "debug";
#endif
  return {{"cpu", cpu},
          {"logical_cores", std::thread::hardware_concurrency()},
          {"compiler", compiler},
          {"build", build}};
}

}  // namespace host
