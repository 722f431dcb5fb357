// Episodes flown by several processes under MPI: rank 0 runs NEAT and hands out chunks of a
// batch's (genome, episode seed) jobs; every rank, rank 0 included, flies chunks on its own
// worker threads, and each chunk's scores go back by job index, so the number of ranks and
// threads cannot change a run. A worker that does not answer within the deadline has its chunk
// flown elsewhere and is sent nothing more. Only whole batches cross the network, never a step.
#pragma once

#include <atomic>
#include <memory>
#include <string>

#include "neatpilot/host/episode/local_farm.hpp"

namespace npmpi {

/// MPI for the life of the process (MPI_Init_thread .. MPI_Finalize).
class MpiWorld {
 public:
  MpiWorld(int& argc, char**& argv);
  ~MpiWorld();
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Ends every rank at once (an error on rank 0 before the workers were released).
  [[noreturn]] static void abortAll(int code);
  /// After a process has died, MPI_Finalize would wait for it for ever: the survivors leave
  /// without it.
  void leaveWithoutFinalize() { finalize_ = false; }

 private:
  int rank_ = 0, size_ = 1;
  bool finalize_ = true;
};

struct MpiFarmOptions {
  double deadline_s = 300;  // a chunk not answered within this drops its worker
};

/// Where each chunk of a batch of `jobs` begins, and `jobs` last: each chunk takes a
/// 2 x `processes`-th of the jobs still left, so the first are large (few messages) and the last
/// single episodes (a batch's tail waits for one episode, not for a large chunk).
std::vector<std::size_t> chunkStarts(std::size_t jobs, std::size_t processes);

/// Rank 0's side. Hands the run's configuration to the workers when made, and tells them to
/// stop when destroyed (and `world` not to finalize when a worker was lost).
class MpiFarm final : public host::EpisodeFarm {
 public:
  MpiFarm(MpiWorld& world, host::LocalFarm& local, const std::string& config_ini,
          MpiFarmOptions options);
  ~MpiFarm() override;
  std::vector<host::EpisodeScore> fly(std::span<const neat::Genome> genomes,
                                      std::span<const host::EpisodeJob> jobs,
                                      const std::atomic<bool>* stop) override;
  int workersAnswering() const;
  /// True once a worker has been dropped (then no rank may call MPI_Finalize).
  bool lostAWorker() const;

 private:
  struct State;
  class ChunkQueue;
  struct BatchTraffic;
  void serveWorkers(ChunkQueue& queue, std::span<const neat::Genome> genomes,
                    std::span<const host::EpisodeJob> jobs, std::vector<host::EpisodeScore>& out,
                    const std::atomic<bool>* stop, BatchTraffic& traffic);

  std::unique_ptr<State> state_;
};

/// A worker rank's whole life: the configuration from rank 0, then chunks until rank 0 says
/// stop (0) or the process is interrupted (130). Tells `world` when rank 0 lost a worker.
int runWorker(MpiWorld& world, int threads, const std::atomic<bool>* stop);

}  // namespace npmpi
