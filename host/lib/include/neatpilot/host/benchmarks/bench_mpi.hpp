// Scaling of `train --mpi` on this machine: the same short run under mpirun with 1, 2, ...
// processes (one thread each), rounds alternated so that a drift of the machine's speed falls on
// every count alike; episodes per second and the parallel efficiency against one process.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "neatpilot/host/config/config.hpp"

namespace host {

struct MpiScalingOptions {
  std::string mpirun = "mpirun";
  std::string neatpilot;  // this executable
  std::vector<int> ranks{1, 2};
  int generations = 12;
  int rounds = 2;
};

/// Throws std::runtime_error with mpirun's own words when a run fails (Open MPI refuses root
/// unless OMPI_ALLOW_RUN_AS_ROOT and OMPI_ALLOW_RUN_AS_ROOT_CONFIRM are set).
nlohmann::json benchMpiScaling(const Config& config, const MpiScalingOptions& options);

}  // namespace host
