#include "neatpilot/report/live_server.hpp"

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <thread>

#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/host/pilots/pilot_file.hpp"
#include "neatpilot/host/training/run_directory.hpp"
#include "neatpilot/report/report_page.hpp"

// last: it brings <resolv.h>, whose _res macro would break Eigen's templates included after it
#include <httplib.h>

namespace report {
namespace {

namespace fs = std::filesystem;

// the champion file's identity: a new champion is a new file (written and renamed)
struct FileStamp {
  fs::file_time_type time{};
  std::uintmax_t size = 0;
  bool present = false;
  bool operator==(const FileStamp&) const = default;
};

FileStamp stampOf(const fs::path& p) {
  std::error_code ec;
  FileStamp s;
  s.time = fs::last_write_time(p, ec);
  if (ec) return {};
  s.size = fs::file_size(p, ec);
  s.present = !ec;
  return s;
}

}  // namespace

struct LiveServer::State {
  LiveServerOptions options;
  ChampionFlier flier;
  httplib::Server server;
  std::thread thread;
  std::atomic<bool> listen_returned{false};
  int port = 0;

  std::mutex mutex;  // guards what follows
  FileStamp champion_seen;
  int champion_version = 0;  // 0: no champion yet
  int flown_version = 0;
  int flown_generation = 0;
  std::string flown_csv;

  // the run whose champion the page replays: the first one
  fs::path championFile() const {
    return host::RunDirectory(options.sources.run_dirs.front()).champion();
  }

  int championVersion() {
    const auto stamp = stampOf(championFile());
    std::lock_guard lock(mutex);
    if (stamp.present && !(stamp == champion_seen)) {
      champion_seen = stamp;
      ++champion_version;
    }
    return champion_version;
  }

  int generations() const {
    int n = 0;
    for (const auto& dir : options.sources.run_dirs) n += generationsWritten(dir);
    return n;
  }

  nlohmann::json flight() {
    const int version = championVersion();
    std::lock_guard lock(mutex);
    if (version > 0 && version != flown_version) {
      const auto& dir = options.sources.run_dirs.front();
      flown_generation = host::readPilotFile(championFile().string()).generation;
      flown_csv = thinTelemetry(flier(dir), options.sources.telemetry_hz, dir + " (live flight)");
      flown_version = version;
    }
    return {
        {"flight", flown_version}, {"generation", flown_generation}, {"telemetry_csv", flown_csv}};
  }

  // on a loopback address only the loopback's own names: a page elsewhere that rebinds its
  // name to 127.0.0.1 sends its own name and is refused; bound elsewhere, the user asked for
  // other machines to watch
  bool hostAllowed(const std::string& host_header) const {
    const bool loopback =
        options.host == "127.0.0.1" || options.host == "localhost" || options.host == "::1";
    if (!loopback) return true;
    const std::string p = ":" + std::to_string(port);
    return host_header == "127.0.0.1" + p || host_header == "localhost" + p ||
           host_header == "[::1]" + p;
  }

  void routes() {
    server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      if (hostAllowed(req.get_header_value("Host"))) {
        return httplib::Server::HandlerResponse::Unhandled;
      }
      res.status = 403;
      res.set_content("neatpilot serves this page to its own host name only\n", "text/plain");
      return httplib::Server::HandlerResponse::Handled;
    });
    // what one slow or idle client can hold: a worker for a few seconds, a small request
    server.set_read_timeout(options.client_read_timeout_s, 0);
    server.set_write_timeout(10, 0);
    server.set_keep_alive_timeout(options.client_read_timeout_s);
    server.set_keep_alive_max_count(50);
    server.set_payload_max_length(64 * 1024);
    server.new_task_queue = [] { return new httplib::ThreadPool(32); };
    server.set_default_headers({{"Content-Security-Policy", contentSecurityPolicy()},
                                {"X-Content-Type-Options", "nosniff"},
                                {"Referrer-Policy", "no-referrer"}});
    auto guarded = [](auto body) {
      return [body](const httplib::Request&, httplib::Response& res) {
        try {
          body(res);
        } catch (const std::exception& e) {
          res.status = 500;
          res.set_content(nlohmann::json{{"error", e.what()}}.dump(), "application/json");
        }
      };
    };
    server.Get("/", guarded([this](httplib::Response& res) {
                 res.set_content(renderPage(reportJson(options.sources, true)),
                                 "text/html; charset=utf-8");
               }));
    server.Get("/api/data", guarded([this](httplib::Response& res) {
                 res.set_content(
                     reportJson(options.sources, true)
                         .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                     "application/json");
               }));
    server.Get("/api/status", guarded([this](httplib::Response& res) {
                 const int version = championVersion();
                 int generation = 0;
                 {
                   std::lock_guard lock(mutex);
                   generation = flown_version == version ? flown_generation : 0;
                 }
                 res.set_content(nlohmann::json{{"generations", generations()},
                                                {"flight", version},
                                                {"flight_generation", generation}}
                                     .dump(),
                                 "application/json");
               }));
    // browsers ask for it unbidden; the page has none
    server.Get("/favicon.ico",
               [](const httplib::Request&, httplib::Response& res) { res.status = 204; });
    server.Get("/api/flight", guarded([this](httplib::Response& res) {
                 res.set_content(flight().dump(), "application/json");
               }));
  }
};

LiveServer::LiveServer(LiveServerOptions options, ChampionFlier flier)
    : state_(std::make_unique<State>()) {
  if (options.sources.run_dirs.empty()) throw host::UsageError("serve: no run directory given");
  state_->options = std::move(options);
  state_->flier = std::move(flier);
  state_->routes();
  // httplib's default adds SO_REUSEPORT, which would let a second server share a busy port
  state_->server.set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  auto& o = state_->options;
  state_->port = o.port == 0 ? state_->server.bind_to_any_port(o.host)
                             : (state_->server.bind_to_port(o.host, o.port) ? o.port : -1);
  if (state_->port <= 0) {
    // the world, not the command line: exit 1 like a busy serial port
    throw std::runtime_error("cannot listen on " + o.host + ":" + std::to_string(o.port) +
                             " (is another program using the port?)");
  }
  state_->thread = std::thread([s = state_.get()] {
    s->server.listen_after_bind();
    s->listen_returned = true;
  });
}

LiveServer::~LiveServer() {
  // stop() only ends a server that is listening: wait for the thread to get there
  while (!state_->server.is_running() && !state_->listen_returned) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  state_->server.stop();
  if (state_->thread.joinable()) state_->thread.join();
}

int LiveServer::port() const {
  return state_->port;
}

std::string LiveServer::url() const {
  return "http://" + state_->options.host + ":" + std::to_string(state_->port) + "/";
}

}  // namespace report
