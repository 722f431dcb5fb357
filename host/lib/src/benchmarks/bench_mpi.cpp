#include "neatpilot/host/benchmarks/bench_mpi.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "neatpilot/fwexport/run_program.hpp"
#include "neatpilot/host/training/run_directory.hpp"

namespace host {
namespace {

namespace fs = std::filesystem;

struct RunFigures {
  double wall_s = 0;  // sum of the generations' walls (timing.csv): start-up and replay aside
  double episodes = 0;
};

// the episodes (generations.csv's last evaluations) over the generations' summed wall
RunFigures readRun(const fs::path& dir) {
  RunFigures f;
  std::ifstream timing(RunDirectory(dir).timing());
  std::string line;
  std::getline(timing, line);
  while (std::getline(timing, line)) {
    const auto a = line.find(',');
    const auto b = line.find(',', a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    f.wall_s += std::stod(line.substr(a + 1, b - a - 1));
  }
  std::ifstream generations(RunDirectory(dir).generations());
  std::string header, last;
  std::getline(generations, header);
  while (std::getline(generations, line)) {
    if (!line.empty()) last = line;
  }
  // the evaluations column by its name, as its place may change
  std::size_t column = 0;
  {
    std::stringstream h(header);
    for (std::string name; std::getline(h, name, ','); ++column) {
      if (name == "evaluations") break;
    }
  }
  std::stringstream row(last);
  std::string cell;
  for (std::size_t i = 0; i <= column && std::getline(row, cell, ','); ++i) {
  }
  if (cell.empty() || f.wall_s <= 0) {
    throw std::runtime_error("bench mpi: " + dir.string() + " holds no finished run");
  }
  f.episodes = std::stod(cell);
  return f;
}

}  // namespace

nlohmann::json benchMpiScaling(const Config& config, const MpiScalingOptions& o) {
  const fs::path dir =
      fs::temp_directory_path() / ("neatpilot_bench_mpi_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // the runs' directories go whatever happens
  struct RemoveAfter {
    fs::path dir;
    ~RemoveAfter() {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
  } const remove_after{dir};
  const fs::path ini = dir / "config.ini";
  std::ofstream(ini) << config.toIni();
  nlohmann::json runs = nlohmann::json::array();
  std::vector<double> sum_rate(o.ranks.size(), 0.0);
  for (int round = 0; round < o.rounds; ++round) {
    for (std::size_t i = 0; i < o.ranks.size(); ++i) {
      const int n = o.ranks[i];
      const fs::path out = dir / ("run_" + std::to_string(n) + "_" + std::to_string(round));
      const std::vector<std::string> argv = {o.mpirun,
                                             "-n",
                                             std::to_string(n),
                                             o.neatpilot,
                                             "train",
                                             "--config",
                                             ini.string(),
                                             "--generations",
                                             std::to_string(o.generations),
                                             "--threads",
                                             "1",
                                             "--mpi",
                                             "--json",
                                             "--out",
                                             out.string()};
      std::string log;
      if (fwexport::runProgram(argv, log, 3600) != 0) {
        throw std::runtime_error("bench mpi: mpirun -n " + std::to_string(n) + " failed:\n" +
                                 log.substr(0, 2000));
      }
      const auto f = readRun(out);
      const double rate = f.episodes / f.wall_s;
      sum_rate[i] += rate;
      runs.push_back({{"ranks", n},
                      {"round", round + 1},
                      {"wall_s", f.wall_s},
                      {"episodes", f.episodes},
                      {"episodes_per_s", rate}});
    }
  }
  nlohmann::json j{{"mpi_runs", runs},
                   {"mpi_generations", o.generations},
                   {"mpi_population", config.getInt("neat.population_size")}};
  const double one = sum_rate.front() / o.rounds;  // ranks[0] is 1
  for (std::size_t i = 0; i < o.ranks.size(); ++i) {
    const double rate = sum_rate[i] / o.rounds;
    const std::string n = std::to_string(o.ranks[i]);
    j["mpi_episodes_per_s_" + n + "_ranks"] = rate;
    j["mpi_efficiency_" + n + "_ranks"] = rate / (o.ranks[i] * one);
  }
  return j;
}

}  // namespace host
