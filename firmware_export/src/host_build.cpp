#include "neatpilot/fwexport/host_build.hpp"

#include "neatpilot/fwexport/run_program.hpp"

#include <dlfcn.h>

#include <array>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fwexport {
namespace {

// generated networks read a few dozen inputs and keep a few hundred bytes of state; sizes beyond
// these come from an edited file and would have the host read past its buffers or allocate
// gigabytes
constexpr int kMaxInputs = 256;
constexpr std::uint32_t kMaxStateBytes = 1u << 20;

std::string compiler() {
  const char* cc = std::getenv("CC");
  return cc && *cc ? cc : "cc";
}

int inputsFromHeader(const std::string& header_path, const std::string& prefix) {
  std::ifstream in(header_path);
  std::string upper = prefix;
  for (auto& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  const std::string key = "#define " + upper + "_INPUTS ";
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key, 0) != 0) continue;
    // bounded: the host feeds the network this many inputs from a buffer of its own
    int n = 0;
    const auto text = line.substr(key.size());
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
    if (ec != std::errc() || end == text.data() || n < 1 || n > kMaxInputs) {
      throw BuildError(header_path + ": " + upper + "_INPUTS must be 1.." +
                       std::to_string(kMaxInputs) + ", not \"" + text + "\"");
    }
    return n;
  }
  throw BuildError(header_path + ": no " + upper + "_INPUTS");
}

}  // namespace

HostBuild HostBuild::compile(const std::string& dir, const std::string& prefix) {
  namespace fs = std::filesystem;
  // absolute, so that no directory name reads as an option ("-x") or a response file ("@x")
  const fs::path d = fs::absolute(dir);
  const fs::path so = d / "build" / ("lib" + prefix + "_net.so");
  fs::create_directories(so.parent_path());
  std::vector<std::string> argv{compiler()};
  argv.insert(argv.end(), strictCFlags().begin(), strictCFlags().end());
  argv.insert(argv.end(),
              {"-O2", "-fPIC", "-shared", "-o", so.string(), (d / (prefix + "_net.c")).string()});
  std::string log;
  if (runProgram(argv, log) != 0) {
    std::string cmd;
    for (const auto& a : argv) cmd += (cmd.empty() ? "" : " ") + a;
    throw BuildError("compiling the exported network failed: " + cmd + "\n" + log);
  }
  HostBuild b;
  b.inputs_ = inputsFromHeader((d / (prefix + "_net.h")).string(), prefix);
  b.handle_ = ::dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!b.handle_) throw BuildError(std::string("cannot load ") + so.string() + ": " + dlerror());
  const auto* bytes =
      static_cast<const std::uint32_t*>(::dlsym(b.handle_, (prefix + "_state_bytes").c_str()));
  b.reset_ = reinterpret_cast<void (*)(void*)>(::dlsym(b.handle_, (prefix + "_reset").c_str()));
  b.step_ = reinterpret_cast<void (*)(void*, const std::int16_t*, std::int16_t*)>(
      ::dlsym(b.handle_, (prefix + "_step").c_str()));
  if (!bytes || !b.reset_ || !b.step_) {
    throw BuildError(so.string() + " lacks " + prefix + "_state_bytes, _reset or _step");
  }
  if (*bytes == 0 || *bytes > kMaxStateBytes) {
    throw BuildError(so.string() + ": " + prefix + "_state_bytes is " + std::to_string(*bytes) +
                     ", outside 1.." + std::to_string(kMaxStateBytes));
  }
  b.state_.assign(*bytes, 0);
  b.reset();
  return b;
}

HostBuild::HostBuild(HostBuild&& o) noexcept
    : handle_(o.handle_),
      reset_(o.reset_),
      step_(o.step_),
      state_(std::move(o.state_)),
      inputs_(o.inputs_) {
  o.handle_ = nullptr;
}

HostBuild::~HostBuild() {
  if (handle_) ::dlclose(handle_);
}

void HostBuild::reset() {
  reset_(state_.data());
}

void HostBuild::step(std::span<const std::int16_t> in, std::span<std::int16_t> rc_us) {
  step_(state_.data(), in.data(), rc_us.data());
}

}  // namespace fwexport
