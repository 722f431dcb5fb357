#include "neatpilot/mpi/mpi_farm.hpp"

#include <mpi.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <thread>
#include <type_traits>

#include "neatpilot/host/config/config.hpp"
#include "neatpilot/host/training/training_setup.hpp"
#include "neatpilot/neat/genome_json.hpp"

namespace npmpi {
namespace {

using clock_type = std::chrono::steady_clock;

constexpr int kTagChunk = 1;   // rank 0 -> worker: JSON {id, genomes, jobs}
constexpr int kTagResult = 2;  // worker -> rank 0: chunk id, then its EpisodeScores
constexpr int kTagStop = 3;    // rank 0 -> worker: no more chunks

static_assert(std::is_trivially_copyable_v<host::EpisodeScore>,
              "scores cross between processes as bytes");

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

void broadcastText(std::string& text) {
  auto length = static_cast<std::uint64_t>(text.size());
  check(MPI_Bcast(&length, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "broadcasting the config");
  text.resize(length);
  check(MPI_Bcast(text.data(), static_cast<int>(length), MPI_CHAR, 0, MPI_COMM_WORLD),
        "broadcasting the config");
}

// the jobs of one chunk with only the genomes they fly; each genome's JSON is made once a
// batch (`encoded`, by genome index), however many chunks carry it
std::string chunkText(std::uint64_t id, std::span<const neat::Genome> genomes,
                      std::span<const host::EpisodeJob> jobs, std::vector<std::string>& encoded) {
  std::map<std::uint32_t, bool> used;
  for (const auto& j : jobs) used[j.genome] = true;
  std::string text = "{\"id\":" + std::to_string(id) + ",\"genomes\":[";
  bool first = true;
  for (const auto& [index, _] : used) {
    auto& json = encoded[index];
    if (json.empty()) json = neat::genomeToJson(genomes[index]).dump();
    text += (first ? "[" : ",[") + std::to_string(index) + "," + json + "]";
    first = false;
  }
  nlohmann::json js = nlohmann::json::array();
  for (const auto& j : jobs) {
    if (j.duration_s > 0) {
      js.push_back({j.genome, std::to_string(j.seed), j.duration_s});
    } else {
      js.push_back({j.genome, std::to_string(j.seed)});
    }
  }
  return text + "],\"jobs\":" + js.dump() + "}";
}

}  // namespace

MpiWorld::MpiWorld(int& argc, char**& argv) {
  int provided = 0;
  check(MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided), "MPI_Init_thread");
  if (provided < MPI_THREAD_SERIALIZED) {
    MPI_Finalize();
    throw std::runtime_error("MPI: this MPI library cannot be called from a second thread");
  }
  // a worker that dies must not take rank 0 with it: errors come back as codes
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiWorld::~MpiWorld() {
  if (finalize_) MPI_Finalize();
}

void MpiWorld::abortAll(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::abort();  // MPI_Abort does not return
}

struct MpiFarm::State {
  MpiWorld& world;
  host::LocalFarm& local;
  MpiFarmOptions options;
  int size = 1;
  std::vector<char> answering;                // by rank; rank 0 is this process
  std::vector<std::string> unanswered_sends;  // chunks sent to ranks given up on
};

MpiFarm::MpiFarm(MpiWorld& world, host::LocalFarm& local, const std::string& config_ini,
                 MpiFarmOptions options)
    : state_(std::make_unique<State>(State{world, local, options, 1, {}, {}})) {
  MPI_Comm_size(MPI_COMM_WORLD, &state_->size);
  state_->answering.assign(static_cast<std::size_t>(state_->size), 1);
  std::string text = config_ini;
  broadcastText(text);
  spdlog::info("mpi: {} processes, {} threads here", state_->size, local.size());
}

MpiFarm::~MpiFarm() {
  // every worker, answering or not (one that was only slow must still end); a dead one's
  // message goes nowhere. The byte says whether one was lost: then nobody finalizes.
  static const char lost[2] = {0, 1};
  const char* flag = lostAWorker() ? &lost[1] : &lost[0];
  if (lostAWorker()) state_->world.leaveWithoutFinalize();
  for (int r = 1; r < state_->size; ++r) {
    MPI_Request request;
    if (MPI_Isend(flag, 1, MPI_CHAR, r, kTagStop, MPI_COMM_WORLD, &request) == MPI_SUCCESS) {
      MPI_Request_free(&request);
    }
  }
}

bool MpiFarm::lostAWorker() const {
  return workersAnswering() + 1 < state_->size;
}

std::vector<std::size_t> chunkStarts(std::size_t jobs, std::size_t processes) {
  std::vector<std::size_t> starts{0};
  const std::size_t divisor = 2 * std::max<std::size_t>(1, processes);
  for (std::size_t at = 0; at < jobs;) {
    at += std::max<std::size_t>(1, (jobs - at + divisor - 1) / divisor);
    starts.push_back(at);
  }
  return starts;
}

int MpiFarm::workersAnswering() const {
  int n = 0;
  for (int r = 1; r < state_->size; ++r) n += state_->answering[static_cast<std::size_t>(r)];
  return n;
}

// A batch's chunks: which are waiting to be flown (here or at a worker), which are done. Shared
// by rank 0's fliers and its comms thread.
class MpiFarm::ChunkQueue {
 public:
  ChunkQueue(std::size_t jobs, std::size_t processes) : starts_(chunkStarts(jobs, processes)) {
    for (std::size_t c = 0; c < chunks(); ++c) pending_.push_back(c);
    finished_.assign(chunks(), 0);
  }
  std::size_t chunks() const { return starts_.size() - 1; }
  std::size_t begin(std::size_t c) const { return starts_[c]; }
  std::size_t end(std::size_t c) const { return starts_[c + 1]; }

  std::optional<std::size_t> take() {
    const std::lock_guard lock(mutex_);
    if (pending_.empty()) return std::nullopt;
    const auto c = pending_.front();
    pending_.pop_front();
    return c;
  }
  /// A chunk whose worker was dropped: the next to fly, wherever.
  void putBack(std::size_t c) {
    const std::lock_guard lock(mutex_);
    pending_.push_front(c);
    changed_.notify_all();
  }
  void finish(std::size_t c) {
    const std::lock_guard lock(mutex_);
    if (!finished_[c]) {
      finished_[c] = 1;
      ++done_;
    }
    changed_.notify_all();
  }
  /// Ends the batch at once (an MPI error): nothing more is flown.
  void abandonAll() {
    const std::lock_guard lock(mutex_);
    pending_.clear();
    done_ = chunks();
    changed_.notify_all();
  }
  std::size_t pendingCount() {
    const std::lock_guard lock(mutex_);
    return pending_.size();
  }
  bool allDone() {
    const std::lock_guard lock(mutex_);
    return done_ >= chunks();
  }
  /// Waits until a chunk is pending (true) or all are done (false).
  bool waitForWork() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return done_ >= chunks() || !pending_.empty(); });
    return done_ < chunks();
  }

 private:
  std::vector<std::size_t> starts_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::size_t> pending_;
  std::vector<char> finished_;
  std::size_t done_ = 0;
};

struct MpiFarm::BatchTraffic {
  std::size_t bytes_out = 0, bytes_back = 0, remote_chunks = 0;
};

// Rank 0's comms thread during a batch, the only thread that calls MPI then: it keeps every
// answering worker two chunks deep, files their answers by job index, and drops a worker that
// misses the deadline (its chunks go back to the queue).
void MpiFarm::serveWorkers(ChunkQueue& queue, std::span<const neat::Genome> genomes,
                           std::span<const host::EpisodeJob> jobs,
                           std::vector<host::EpisodeScore>& out, const std::atomic<bool>* stop,
                           BatchTraffic& traffic) {
  auto& s = *state_;
  const auto processes = static_cast<std::size_t>(1 + workersAnswering());
  // chunks sent to a rank and not yet answered, oldest first: the next one waits at the rank
  // while it flies the first, so that it never idles for a round trip to rank 0
  struct Sent {
    std::size_t chunk = 0;
    clock_type::time_point since;  // when the rank could begin it (its turn came)
    std::string text;
    MPI_Request request = MPI_REQUEST_NULL;
  };
  constexpr std::size_t kAhead = 2;
  std::vector<std::deque<Sent>> sent(static_cast<std::size_t>(s.size));
  std::vector<char> buffer;
  std::vector<std::string> encoded(genomes.size());
  std::optional<clock_type::time_point> stopped_at;
  int idle_polls = 0;
  // a rank given up on: its chunks (when `requeue`) go back to the others; a send may still be
  // under way, so its bytes must outlive this batch
  auto abandon = [&](std::size_t r, bool requeue) {
    for (auto& c : sent[r]) {
      if (requeue) {
        queue.putBack(c.chunk);
      } else {
        queue.finish(c.chunk);  // stopped: counts as not flown
      }
      if (c.request != MPI_REQUEST_NULL) MPI_Request_free(&c.request);
      s.unanswered_sends.push_back(std::move(c.text));
    }
    sent[r].clear();
  };
  while (!queue.allDone()) {
    bool idle = true;
    const bool stopping = stop && stop->load();
    if (stopping && !stopped_at) {
      stopped_at = clock_type::now();
      // nothing more is handed out: what is left counts as not flown
      while (const auto c = queue.take()) queue.finish(*c);
    }
    for (int r = 1; r < s.size && !stopping; ++r) {
      auto& at_rank = sent[static_cast<std::size_t>(r)];
      while (s.answering[static_cast<std::size_t>(r)] && at_rank.size() < kAhead) {
        // a second chunk only while plenty are left: at a batch's end a chunk waiting at a
        // busy rank would keep the others idle
        if (!at_rank.empty() && queue.pendingCount() < processes) break;
        const auto c = queue.take();
        if (!c) break;
        Sent& x = at_rank.emplace_back();
        x.chunk = *c;
        x.since = clock_type::now();
        x.text = chunkText(*c, genomes,
                           jobs.subspan(queue.begin(*c), queue.end(*c) - queue.begin(*c)), encoded);
        traffic.bytes_out += x.text.size();
        ++traffic.remote_chunks;
        check(MPI_Isend(x.text.data(), static_cast<int>(x.text.size()), MPI_CHAR, r, kTagChunk,
                        MPI_COMM_WORLD, &x.request),
              "sending a chunk");
        idle = false;
      }
    }
    int flag = 0;
    MPI_Status status;
    check(MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &status),
          "waiting for results");
    if (flag) {
      idle = false;
      int bytes = 0;
      MPI_Get_count(&status, MPI_BYTE, &bytes);
      buffer.resize(static_cast<std::size_t>(bytes));
      traffic.bytes_back += buffer.size();
      check(MPI_Recv(buffer.data(), bytes, MPI_BYTE, status.MPI_SOURCE, kTagResult, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE),
            "receiving results");
      const auto r = static_cast<std::size_t>(status.MPI_SOURCE);
      std::uint64_t id = 0;
      if (buffer.size() >= sizeof id) std::memcpy(&id, buffer.data(), sizeof id);
      auto& at_rank = sent[r];
      // a rank answers its chunks in order; a dropped rank's late answer, or one for another
      // batch, is not used
      if (s.answering[r] && !at_rank.empty() && at_rank.front().chunk == id) {
        const auto first = queue.begin(id), count = queue.end(id) - first;
        if (buffer.size() != sizeof id + count * sizeof(host::EpisodeScore)) {
          throw std::runtime_error("MPI: rank " + std::to_string(r) +
                                   " answered a chunk with the wrong size");
        }
        std::memcpy(out.data() + first, buffer.data() + sizeof id,
                    count * sizeof(host::EpisodeScore));
        MPI_Wait(&at_rank.front().request, MPI_STATUS_IGNORE);
        at_rank.pop_front();
        if (!at_rank.empty()) at_rank.front().since = clock_type::now();
        queue.finish(id);
      }
    }
    const auto now = clock_type::now();
    for (int r = 1; r < s.size; ++r) {
      auto& at_rank = sent[static_cast<std::size_t>(r)];
      if (at_rank.empty()) continue;
      const double waited = std::chrono::duration<double>(now - at_rank.front().since).count();
      const bool late = waited > s.options.deadline_s;
      const bool given_up = stopped_at && now - *stopped_at > std::chrono::seconds(2);
      if (!late && !given_up) continue;
      if (late) {
        spdlog::warn(
            "mpi: rank {} has not answered for {:.0f} s; its episodes fly elsewhere and it gets "
            "no more",
            r, waited);
        s.answering[static_cast<std::size_t>(r)] = 0;
      }
      abandon(static_cast<std::size_t>(r), late);
    }
    // rank 0's own threads fly meanwhile: this thread keeps out of their way. Each poll costs
    // the core it shares with a flier (Open MPI binds a rank to a core), and every worker has
    // its next chunk already, so an idle poll waits twice as long as the last, from 0.25 ms up
    // to 2 ms
    if (idle) {
      std::this_thread::sleep_for(std::chrono::microseconds(250 << idle_polls));
      idle_polls = std::min(idle_polls + 1, 3);
    } else {
      idle_polls = 0;
    }
  }
}

std::vector<host::EpisodeScore> MpiFarm::fly(std::span<const neat::Genome> genomes,
                                             std::span<const host::EpisodeJob> jobs,
                                             const std::atomic<bool>* stop) {
  auto& s = *state_;
  std::vector<host::EpisodeScore> out(jobs.size());
  if (jobs.empty()) return out;
  ChunkQueue queue(jobs.size(), static_cast<std::size_t>(1 + workersAnswering()));
  BatchTraffic traffic;
  std::exception_ptr comm_error;
  std::thread comm([&] {
    try {
      serveWorkers(queue, genomes, jobs, out, stop, traffic);
    } catch (...) {
      comm_error = std::current_exception();
      queue.abandonAll();
    }
  });
  // this process flies chunks too, until none is left; a chunk put back (its worker dropped)
  // brings it back here
  do {
    s.local.run(s.local.size(), [&](std::size_t w, std::size_t) {
      while (const auto c = queue.take()) {
        for (std::size_t i = queue.begin(*c); i < queue.end(*c); ++i) {
          out[i] =
              s.local.flyJob(w, genomes[jobs[i].genome], jobs[i].seed, stop, jobs[i].duration_s);
        }
        queue.finish(*c);
      }
    });
  } while (queue.waitForWork());
  comm.join();
  if (comm_error) std::rethrow_exception(comm_error);
  spdlog::debug("mpi: {} jobs in {} chunks, {} to other ranks: {} bytes out, {} back", jobs.size(),
                queue.chunks(), traffic.remote_chunks, traffic.bytes_out, traffic.bytes_back);
  return out;
}

int runWorker(MpiWorld& world, int threads, const std::atomic<bool>* stop) {
  std::string ini;
  broadcastText(ini);
  host::Config config;
  config.mergeIniText(ini, "the configuration from rank 0");
  const host::TrainingSetup setup = host::trainingSetupFrom(config, config.getString("train.fc"));
  host::LocalFarm pool(setup, threads);
  std::string text;
  std::vector<char> reply;
  for (;;) {
    int flag = 0;
    MPI_Status status;
    check(MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status), "waiting for rank 0");
    if (!flag) {
      if (stop && stop->load()) return 130;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      continue;
    }
    int count = 0;
    MPI_Get_count(&status, MPI_CHAR, &count);
    text.resize(static_cast<std::size_t>(count));
    check(MPI_Recv(text.data(), count, MPI_CHAR, 0, status.MPI_TAG, MPI_COMM_WORLD,
                   MPI_STATUS_IGNORE),
          "receiving from rank 0");
    if (status.MPI_TAG == kTagStop) {
      if (!text.empty() && text[0] == 1) world.leaveWithoutFinalize();
      return 0;
    }
    if (status.MPI_TAG != kTagChunk) continue;
    const auto j = nlohmann::json::parse(text);
    const auto id = j.at("id").get<std::uint64_t>();
    std::vector<neat::Genome> genomes;
    std::map<std::uint32_t, std::uint32_t> local_index;
    for (const auto& g : j.at("genomes")) {
      local_index[g.at(0).get<std::uint32_t>()] = static_cast<std::uint32_t>(genomes.size());
      genomes.push_back(neat::genomeFromJson(g.at(1), "chunk genome"));
    }
    std::vector<host::EpisodeJob> jobs;
    for (const auto& job : j.at("jobs")) {
      jobs.push_back({local_index.at(job.at(0).get<std::uint32_t>()),
                      std::stoull(job.at(1).get<std::string>()),
                      job.size() > 2 ? job.at(2).get<double>() : 0.0});
    }
    const auto scores = pool.fly(genomes, jobs, stop);
    reply.resize(sizeof id + scores.size() * sizeof(host::EpisodeScore));
    std::memcpy(reply.data(), &id, sizeof id);
    std::memcpy(reply.data() + sizeof id, scores.data(),
                scores.size() * sizeof(host::EpisodeScore));
    check(MPI_Send(reply.data(), static_cast<int>(reply.size()), MPI_BYTE, 0, kTagResult,
                   MPI_COMM_WORLD),
          "sending results");
  }
}

}  // namespace npmpi
