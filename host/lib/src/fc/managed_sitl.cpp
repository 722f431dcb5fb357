#include "neatpilot/host/fc/managed_sitl.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include <spdlog/spdlog.h>

#include "neatpilot/msp/client.hpp"

namespace host {
namespace fs = std::filesystem;
namespace {

using clock_type = std::chrono::steady_clock;

const char* envVarOf(FcAddress::Kind kind) {
  return kind == FcAddress::Kind::BetaflightSitl ? "NEATPILOT_BETAFLIGHT_SITL"
                                                 : "NEATPILOT_INAV_SITL";
}
const char* firmwareName(FcAddress::Kind kind) {
  return kind == FcAddress::Kind::BetaflightSitl ? "betaflight" : "inav";
}

// the ports the firmware binds: its MSP port (TCP) and, for Betaflight, the fdm and RC inputs
std::vector<std::pair<std::uint16_t, bool>> portsOf(FcAddress::Kind kind) {
  if (kind == FcAddress::Kind::BetaflightSitl) {
    return {{kBetaflightSitlMspPort, false}, {9003, true}, {9004, true}};
  }
  return {{kInavSitlMspPort, false}};
}

// socket inodes bound to `port` on this machine's loopback or any address (/proc/net/*)
std::vector<std::string> socketInodes(std::uint16_t port, bool udp) {
  std::vector<std::string> out;
  for (const char* table : udp ? std::vector<const char*>{"/proc/net/udp", "/proc/net/udp6"}
                               : std::vector<const char*>{"/proc/net/tcp", "/proc/net/tcp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::istringstream row(line);
      std::string slot, local, remote, state, queues, timer, retr, uid, timeout, inode;
      row >> slot >> local >> remote >> state >> queues >> timer >> retr >> uid >> timeout >> inode;
      const auto colon = local.rfind(':');
      if (colon == std::string::npos) continue;
      if (std::strtoul(local.c_str() + colon + 1, nullptr, 16) != port) continue;
      if (!udp && state != "0A") continue;  // TCP: listening sockets only
      out.push_back(inode);
    }
  }
  return out;
}

// the process that holds socket `inode`, by a look at every process's descriptors
std::string processOfInode(const std::string& inode) {
  const std::string wanted = "socket:[" + inode + "]";
  std::error_code ec;
  for (const auto& proc : fs::directory_iterator("/proc", ec)) {
    const auto name = proc.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::error_code fd_ec;
    for (const auto& fd : fs::directory_iterator(proc.path() / "fd", fd_ec)) {
      std::error_code link_ec;
      if (fs::read_symlink(fd.path(), link_ec).string() != wanted) continue;
      std::ifstream comm(proc.path() / "comm");
      std::string command;
      std::getline(comm, command);
      return "pid " + name + " (" + command + ")";
    }
  }
  return "a process this user cannot see";
}

// runs `argv` in `dir` with its output to `log`, in a process group of its own (a Ctrl-C in the
// terminal reaches neatpilot, which stops it) that dies with neatpilot
pid_t spawn(const std::vector<std::string>& argv, const std::string& dir, const std::string& log) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (out < 0) throw std::runtime_error("cannot write the SITL's log " + log);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(out);
    throw std::runtime_error(std::string("cannot start the SITL: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    const int null_in = ::open("/dev/null", O_RDONLY);
    if (null_in >= 0) ::dup2(null_in, 0);
    ::dup2(out, 1);
    ::dup2(out, 2);
    if (::chdir(dir.c_str()) != 0) ::_exit(126);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ::close(out);
  return pid;
}

// waits up to `timeout_s` for `pid` to end; its exit status, or nothing if it still runs
std::optional<int> waitFor(pid_t pid, double timeout_s) {
  const auto deadline = clock_type::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    int status = 0;
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (r < 0) return -1;
    if (clock_type::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void killGroup(pid_t pid) {
  ::kill(-pid, SIGKILL);
  ::kill(pid, SIGKILL);
  (void)waitFor(pid, 5);
}

// marks a working directory whose log a run named on error: no later run removes it
constexpr const char* kKeptMarker = "kept-for-its-log";

// the working directories of earlier runs that were killed (their pid is in the name), but
// not those kept for their log
void removeStaleDirectories() {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path(), ec)) {
    const auto name = e.path().filename().string();
    if (name.rfind("neatpilot-sitl-", 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + 15, nullptr, 10);
    if (pid <= 0 || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    if (fs::exists(e.path() / kKeptMarker, ec)) continue;
    std::error_code ignored;
    fs::remove_all(e.path(), ignored);
  }
}

std::string stateDir(FcAddress::Kind kind) {
  const char* state = std::getenv("XDG_STATE_HOME");
  const char* home = std::getenv("HOME");
  const fs::path base = state && *state ? fs::path(state)
                        : home && *home ? fs::path(home) / ".local" / "state"
                                        : fs::temp_directory_path();
  return (base / "neatpilot" / (std::string(firmwareName(kind)) + "-sitl")).string();
}

}  // namespace

std::optional<ManagedSitlOptions> managedSitlFor(const FcAddress& address,
                                                 const FcSettings& settings,
                                                 const std::atomic<bool>* stop) {
  if (address.kind != FcAddress::Kind::BetaflightSitl &&
      address.kind != FcAddress::Kind::InavSitl) {
    return std::nullopt;
  }
  ManagedSitlOptions o;
  o.kind = address.kind;
  o.binary = settings.sitl_binary;
  // a SITL on another host or in a network namespace is the user's to start
  const bool here = address.text == "betaflight-sitl" || address.text == "inav-sitl";
  if (o.binary.empty()) {
    const char* env = std::getenv(envVarOf(address.kind));
    if (env && here) o.binary = env;
  }
  if (o.binary.empty()) return std::nullopt;
  if (!here) {
    throw UsageError(
        "--fc " + address.text + ": neatpilot starts a SITL on this host only; give --fc " +
        (address.kind == FcAddress::Kind::BetaflightSitl ? "betaflight-sitl" : "inav-sitl") +
        ", or leave sitl.binary and " + envVarOf(address.kind) +
        " unset and start that SITL yourself");
  }
  o.keep_eeprom = settings.sitl_keep_eeprom;
  o.stop = stop;
  return o;
}

std::string portHolder(std::uint16_t port, bool udp) {
  const auto inodes = socketInodes(port, udp);
  if (inodes.empty()) return {};
  return processOfInode(inodes.front());
}

ManagedSitl::ManagedSitl(const ManagedSitlOptions& options) : options_(options) {
  const std::string setting = "sitl.binary (or " + std::string(envVarOf(options.kind)) + ")";
  if (!fs::is_regular_file(options.binary) || ::access(options.binary.c_str(), X_OK) != 0) {
    throw UsageError(setting + " " + options.binary + ": not an executable file");
  }
  for (const auto& [port, udp] : portsOf(options.kind)) {
    if (const auto holder = portHolder(port, udp); !holder.empty()) {
      throw UsageError(std::string(udp ? "UDP" : "TCP") + " port " + std::to_string(port) +
                       ", which the SITL needs, is held by " + holder +
                       ": stop it, or fly the SITL that runs there without --sitl-binary");
    }
  }
  if (options.keep_eeprom) {
    dir_ = stateDir(options.kind);
    fs::create_directories(dir_);
    temporary_dir_ = false;
  } else {
    removeStaleDirectories();
    std::string pattern =
        (fs::temp_directory_path() / ("neatpilot-sitl-" + std::to_string(::getpid()) + "-XXXXXX"))
            .string();
    if (!::mkdtemp(pattern.data())) {
      throw std::runtime_error("cannot make a working directory for the SITL");
    }
    dir_ = pattern;
  }
  log_ = (fs::path(dir_) / "sitl.log").string();
  launch();
}

void ManagedSitl::restart() {
  stop();
  launch();
}

void ManagedSitl::launch() {
  const std::string binary = fs::absolute(options_.binary).string();
  std::vector<std::string> argv{binary};
  if (options_.kind == FcAddress::Kind::InavSitl) {
    argv.push_back("--path=" + (fs::path(dir_) / "eeprom.bin").string());
  }
  pid_ = spawn(argv, dir_, log_);
  // ready once the process itself listens on its MSP port (no connection needed: SITL serves
  // one MSP client at a time)
  const auto msp_port = portsOf(options_.kind).front().first;
  const auto deadline = clock_type::now() + std::chrono::duration<double>(options_.start_timeout_s);
  const std::string self = "pid " + std::to_string(pid_) + " ";
  for (;;) {
    if (const auto status = waitFor(pid_, 0)) {
      pid_ = -1;
      keepDirectory();
      throw std::runtime_error(binary + " ended (status " + std::to_string(*status) +
                               ") before it opened its ports; its log " + log_ + ":\n" + logTail());
    }
    if (portHolder(msp_port, false).rfind(self, 0) == 0) {
      spdlog::debug("started {} (pid {}) in {}", binary, pid_, dir_);
      return;
    }
    if (options_.stop && options_.stop->load()) {
      stop();
      msp::throwIfStopped(options_.stop, binary);
    }
    if (clock_type::now() >= deadline) {
      keepDirectory();
      stop();
      throw std::runtime_error(binary + " did not open TCP port " + std::to_string(msp_port) +
                               " within " + std::to_string(std::lround(options_.start_timeout_s)) +
                               " s; its log " + log_ + ":\n" + logTail());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

ManagedSitl::~ManagedSitl() {
  stop();
  const bool interrupted = options_.stop && options_.stop->load();
  if (keep_ || (std::uncaught_exceptions() > 0 && !interrupted)) {
    std::cerr << "neatpilot: the SITL's log: " << log_ << "\n";
    keepDirectory();
    return;
  }
  if (temporary_dir_) {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
}

void ManagedSitl::keepDirectory() {
  keep_ = true;
  if (temporary_dir_) std::ofstream(fs::path(dir_) / kKeptMarker).close();
}

void ManagedSitl::stop() noexcept {
  if (pid_ <= 0) return;
  ::kill(-pid_, SIGTERM);
  ::kill(pid_, SIGTERM);
  if (!waitFor(pid_, 3)) killGroup(pid_);
  pid_ = -1;
}

std::string ManagedSitl::logTail() const {
  std::ifstream in(log_);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    lines.push_back(line);
    if (lines.size() > 12) lines.erase(lines.begin());
  }
  std::string out;
  for (const auto& l : lines) out += "  " + l + "\n";
  return out;
}

}  // namespace host
