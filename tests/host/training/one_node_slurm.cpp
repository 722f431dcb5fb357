#include "one_node_slurm.hpp"

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

namespace nptest {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPrograms[] = {
    "/usr/sbin/munged", "/usr/sbin/mungekey", "/usr/sbin/slurmctld", "/usr/sbin/slurmd",
    "/usr/bin/sinfo",   "/usr/bin/sbatch",    "/usr/bin/srun"};

// a TCP port nothing listens on now (the kernel's pick)
int freePort() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  if (s < 0 || ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    if (s >= 0) ::close(s);
    throw std::runtime_error("no free TCP port");
  }
  ::close(s);
  return ntohs(a.sin_port);
}

std::string shortHostName() {
  char name[256] = {};
  ::gethostname(name, sizeof name - 1);
  std::string host(name);
  return host.substr(0, host.find('.'));
}

std::string fileText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string OneNodeSlurm::whyNot() {
  for (const auto* p : kPrograms) {
    if (!fs::exists(p)) {
      return std::string("no ") + p + " (Debian's slurmctld, slurmd, slurm-client and munge)";
    }
  }
  // slurmd starts every job step as its user, which takes root
  if (::geteuid() != 0) return "slurmd runs as root, and this test does not";
  return "";
}

OneNodeSlurm::OneNodeSlurm(const fs::path& dir) : dir_(dir) {
  fs::remove_all(dir_);
  for (const char* sub : {"munge", "state", "spool"}) fs::create_directories(dir_ / sub);
  fs::permissions(dir_ / "munge", fs::perms::owner_all, fs::perm_options::replace);
  const fs::path key = dir_ / "munge" / "munge.key", socket = dir_ / "munge" / "munge.socket";
  auto made = runProcess({"/usr/sbin/mungekey", "--create", "--keyfile=" + key.string()}, 30);
  if (made.exit_code != 0) throw std::runtime_error("mungekey failed: " + made.err);
  // --force: the directories above /tmp are writable by all, which munged otherwise refuses
  munged_ = std::make_unique<BackgroundProcess>(
      std::vector<std::string>{"/usr/sbin/munged", "--foreground", "--force",
                               "--socket=" + socket.string(), "--key-file=" + key.string(),
                               "--pid-file=" + (dir_ / "munge/munged.pid").string(),
                               "--seed-file=" + (dir_ / "munge/munged.seed").string(),
                               "--log-file=" + (dir_ / "munge/munged.log").string()},
      dir_.string(), (dir_ / "munged.out").string());
  for (int i = 0; i < 100 && !fs::exists(socket); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (!fs::exists(socket)) {
    throw std::runtime_error("munged did not open its socket: " + fileText(dir_ / "munged.out") +
                             fileText(dir_ / "munge/munged.log"));
  }
  const std::string host = shortHostName();
  const fs::path conf = dir_ / "slurm.conf";
  {
    std::ofstream c(conf);
    c << "ClusterName=neatpilot\n"
      << "SlurmctldHost=" << host << "(127.0.0.1)\n"
      << "SlurmctldPort=" << freePort() << "\nSlurmdPort=" << freePort() << "\n"
      << "SlurmUser=root\nSlurmdUser=root\n"
      << "AuthType=auth/munge\nCredType=cred/munge\n"
      << "AuthInfo=socket=" << socket.string() << "\n"
      << "StateSaveLocation=" << (dir_ / "state").string() << "\n"
      << "SlurmdSpoolDir=" << (dir_ / "spool").string() << "\n"
      << "SlurmctldPidFile=" << (dir_ / "slurmctld.pid").string() << "\n"
      << "SlurmdPidFile=" << (dir_ / "slurmd.pid").string() << "\n"
      << "SlurmctldLogFile=" << (dir_ / "slurmctld.log").string() << "\n"
      << "SlurmdLogFile=" << (dir_ / "slurmd.log").string()
      << "\n"
      // no cgroups: a test machine or container may not delegate them
      << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
      << "JobAcctGatherType=jobacct_gather/none\n"
      << "SchedulerType=sched/builtin\nSelectType=select/cons_tres\n"
      << "SelectTypeParameters=CR_CPU\n"
      // the job script asks for PMIx itself
      << "MpiDefault=none\nReturnToService=2\n"
      << "NodeName=" << host << " NodeAddr=127.0.0.1 CPUs=" << std::thread::hardware_concurrency()
      << " State=UNKNOWN\n"
      << "PartitionName=test Nodes=" << host << " Default=YES State=UP MaxTime=INFINITE\n";
  }
  ::setenv("SLURM_CONF", conf.c_str(), 1);
  slurmctld_ = std::make_unique<BackgroundProcess>(
      std::vector<std::string>{"/usr/sbin/slurmctld", "-D", "-i", "-f", conf.string()},
      dir_.string(), (dir_ / "slurmctld.out").string());
  slurmd_ = std::make_unique<BackgroundProcess>(
      std::vector<std::string>{"/usr/sbin/slurmd", "-D", "-f", conf.string(), "-N", host},
      dir_.string(), (dir_ / "slurmd.out").string());
  for (int i = 0; i < 60; ++i) {
    const auto state = runProcess({"/usr/bin/sinfo", "-h", "-o", "%T"}, 10);
    if (state.exit_code == 0 && state.out.rfind("idle", 0) == 0) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  throw std::runtime_error("the Slurm node did not become idle in 30 s:\n" +
                           fileText(dir_ / "slurmctld.log") + fileText(dir_ / "slurmd.log"));
}

OneNodeSlurm::~OneNodeSlurm() {
  slurmd_.reset();
  slurmctld_.reset();
  munged_.reset();
  ::unsetenv("SLURM_CONF");
}

}  // namespace nptest
