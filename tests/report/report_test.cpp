// The report's data gathering, page assembly and live server, without a browser (the page
// itself is tested in Chromium by tests/report/report_page_test.cjs).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include <unistd.h>

#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/report/live_server.hpp"
#include "neatpilot/report/report_data.hpp"
#include "neatpilot/report/report_page.hpp"

// last: its <resolv.h> defines a macro that would break Eigen's templates included after it
#include <httplib.h>

namespace {

namespace fs = std::filesystem;

const char* kTelemetryHeader = "time_s,x_m,y_m,z_m,roll_deg\n";

fs::path freshDir(const std::string& name) {
  const auto d =
      fs::temp_directory_path() / ("np_report_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

// a run directory as train leaves it, cut down to what the report reads
fs::path fakeRun(const std::string& name, int generations) {
  const auto d = freshDir(name);
  write(d / "config.ini", "[train]\nseed = 1\n");
  std::string csv = "generation,best_fitness\n";
  for (int g = 1; g <= generations; ++g)
    csv += std::to_string(g) + "," + std::to_string(g * 10) + "\n";
  write(d / "generations.csv", csv);
  return d;
}

void writeChampion(const fs::path& run, int generation) {
  // a pilot file as train writes it: two inputs, one output, one connection
  write(run / "champion.json.tmp", R"({"format":"neatpilot-pilot","version":1,"generation":)" +
                                       std::to_string(generation) + R"(,"episode_seed":"5",
    "inputs":["acc_x","acc_y","acc_z","gyro_x","gyro_y","gyro_z"],"outputs":["throttle","yaw","pitch","roll"],
    "io":{"acc_scale":0.05,"gyro_scale":0.2,"bias_input":1.0,"extra_inputs":[],"rc_min_us":1000.0,
          "rc_max_us":2000.0,"propagation":"synchronous","yaw":"network"},
    "genome":{"format":"neatpilot-genome","version":1,"id":1,"inputs":6,"outputs":4,"fitness":1.0,
      "evaluated":true,"nodes":[
        {"id":0,"kind":"input","activation":"steepened_sigmoid"},{"id":1,"kind":"input","activation":"steepened_sigmoid"},
        {"id":2,"kind":"input","activation":"steepened_sigmoid"},{"id":3,"kind":"input","activation":"steepened_sigmoid"},
        {"id":4,"kind":"input","activation":"steepened_sigmoid"},{"id":5,"kind":"input","activation":"steepened_sigmoid"},
        {"id":6,"kind":"bias","activation":"steepened_sigmoid"},
        {"id":7,"kind":"output","activation":"steepened_sigmoid"},{"id":8,"kind":"output","activation":"steepened_sigmoid"},
        {"id":9,"kind":"output","activation":"steepened_sigmoid"},{"id":10,"kind":"output","activation":"steepened_sigmoid"}],
      "connections":[{"innovation":0,"from":0,"to":7,"weight":0.5,"enabled":true}]}})");
  // renamed into place, as writeFileAtomically does, so the server never reads half a file
  fs::rename(run / "champion.json.tmp", run / "champion.json");
}

TEST(ReportData, ThinTelemetryKeepsTheRateAndTheLastRow) {
  std::string csv = kTelemetryHeader;
  for (int i = 1; i <= 1000; ++i) csv += std::to_string(i * 0.01) + ",0,0,1.5,0\n";  // 100 Hz, 10 s
  const auto thin = report::thinTelemetry(csv, 10, "t.csv");
  std::istringstream in(thin);
  std::string line, last;
  int rows = -1;
  while (std::getline(in, line)) {
    ++rows;
    last = line;
  }
  EXPECT_NEAR(rows, 101, 1);  // 10 a second, and the last row
  EXPECT_EQ(last.substr(0, last.find(',')), std::to_string(10.0));
  EXPECT_THROW(report::thinTelemetry("a,b\n1,2\n", 10, "t.csv"), std::runtime_error);
  EXPECT_THROW(report::thinTelemetry(std::string(kTelemetryHeader) + "x,1,1,1,1\n", 10, "t.csv"),
               std::runtime_error);
}

TEST(ReportData, RefusesADirectoryWithoutARun) {
  const auto empty = freshDir("empty");
  EXPECT_THROW(report::runJson(empty.string(), 50), host::UsageError);
  const auto run = fakeRun("garbled", 1);
  write(run / "generations.csv", "not,a,run\n");
  EXPECT_THROW(report::runJson(run.string(), 50), std::runtime_error);
  // the live page leaves out a directory whose run has not begun
  report::ReportSources s;
  s.run_dirs = {empty.string()};
  EXPECT_EQ(report::reportJson(s, true)["runs"].size(), 0u);
  EXPECT_THROW(report::reportJson(s, false), host::UsageError);
}

// fc-response files: a good one passes through with its name; each missing part is named
TEST(ReportData, AnFcResponseFileIsCheckedPartByPart) {
  const auto d = freshDir("responses");
  const std::string band = R"({"hz":1,"gain_db":-1,"phase_deg":-30,"coherence":0.99})";
  const std::string step = R"({"delay_ms":5,"rise_ms":90,"overshoot_pct":20,"settle_ms":400})";
  const auto file = [&](const std::string& name, const std::string& roll) {
    write(d / name, R"({"fc":"the virtual FC","mode":"angle","axes":{"roll":)" + roll + "}}");
    return (d / name).string();
  };
  const auto good = report::responseFileJson(
      file("good.json", R"({"unit":"deg","step":)" + step + R"(,"frequency_response":[)" + band +
                            R"(],"step_response":{"dt_ms":1,"normalised":[0,0.5,1]}})"));
  EXPECT_EQ(good["name"], "good.json");
  EXPECT_EQ(good["fc"], "the virtual FC");
  EXPECT_EQ(good["axes"]["roll"]["step_response"]["normalised"].size(), 3u);
  // written before the step's trace was recorded: the figures alone are enough
  EXPECT_NO_THROW(report::responseFileJson(
      file("older.json", R"({"step":)" + step + R"(,"frequency_response":[)" + band + "]}")));
  const auto refusal = [&](const std::string& name, const std::string& roll) {
    try {
      report::responseFileJson(file(name, roll));
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal("a.json", R"({"step":)" + step + "}").find("a.json: not an fc-response"),
            std::string::npos);
  EXPECT_NE(refusal("b.json", R"({"step":)" + step + R"(,"frequency_response":[{"hz":1}]})")
                .find("no number 'gain_db'"),
            std::string::npos);
  EXPECT_NE(refusal("c.json", R"({"frequency_response":[]})").find("no \"step\""),
            std::string::npos);
  EXPECT_NE(refusal("e.json", R"({"step":)" + step +
                                  R"(,"frequency_response":[],"step_response":{"dt_ms":1,)"
                                  R"("normalised":[0,"x"]}})")
                .find("non-number"),
            std::string::npos);
  // an FC named by a number: drawn, its name unknown
  write(d / "h.json",
        R"({"fc":7,"axes":{"roll":{"step":)" + step + R"(,"frequency_response":[]}}})");
  EXPECT_EQ(report::responseFileJson((d / "h.json").string())["fc"], "?");
  write(d / "f.json", R"({"fc":"x"})");
  EXPECT_THROW(report::responseFileJson((d / "f.json").string()), std::runtime_error);
  write(d / "g.json", "{not json");
  EXPECT_THROW(report::responseFileJson((d / "g.json").string()), std::runtime_error);
  EXPECT_THROW(report::responseFileJson((d / "missing.json").string()), host::UsageError);
  // a report of responses alone: no runs, the files in order
  report::ReportSources s;
  s.response_files = {(d / "good.json").string(), (d / "older.json").string()};
  const auto j = report::reportJson(s, false);
  EXPECT_EQ(j["runs"].size(), 0u);
  ASSERT_EQ(j["responses"].size(), 2u);
  EXPECT_EQ(j["responses"][1]["name"], "older.json");
}

TEST(ReportPage, DataCannotEndItsScriptElement) {
  const auto run = fakeRun("script", 2);
  write(run / "config.ini", "[task]\nkind = </script><script>alert(1)</script>\n");
  report::ReportSources s;
  s.run_dirs = {run.string()};
  const auto page = report::renderPage(report::reportJson(s, false));
  const auto data_at = page.find("id=\"neatpilot-data\">");
  ASSERT_NE(data_at, std::string::npos);
  const auto data_end = page.find("</script>", data_at);
  const auto data = page.substr(data_at, data_end - data_at);
  EXPECT_NE(data.find("\\u003c/script>"), std::string::npos);  // still there, escaped
  EXPECT_EQ(page.find("<script>alert"), std::string::npos);
  // the libraries are inside, no address to fetch them from
  EXPECT_EQ(page.find("src=\"http"), std::string::npos);
  EXPECT_EQ(page.find("href=\"http"), std::string::npos);
  EXPECT_NE(page.find("Three.js Authors"), std::string::npos);
}

httplib::Result get(httplib::Client& c, const char* path) {
  return c.Get(path);
}

TEST(LiveServer, FollowsGenerationsAndFliesEachNewChampionOnce) {
  const auto run = fakeRun("live", 2);
  int flown = 0;
  report::LiveServerOptions o;
  o.sources.run_dirs = {run.string()};
  report::LiveServer server(o, [&flown](const std::string&) {
    ++flown;
    return std::string(kTelemetryHeader) + "0.01,1,2,3,0\n";
  });
  ASSERT_GT(server.port(), 0);
  httplib::Client c("127.0.0.1", server.port());
  auto status = [&] { return nlohmann::json::parse(get(c, "/api/status")->body); };
  EXPECT_EQ(status()["generations"], 2);
  EXPECT_EQ(status()["flight"], 0);  // no champion yet

  std::ofstream(run / "generations.csv", std::ios::app) << "3,30\n";
  EXPECT_EQ(status()["generations"], 3);

  writeChampion(run, 3);
  EXPECT_EQ(status()["flight"], 1);
  for (int i = 0; i < 2; ++i) {
    const auto flight = nlohmann::json::parse(get(c, "/api/flight")->body);
    EXPECT_EQ(flight["generation"], 3);
    EXPECT_NE(flight["telemetry_csv"].get<std::string>().find("0.01,1,2,3,0"), std::string::npos);
  }
  EXPECT_EQ(flown, 1);  // asked twice, flown once

  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // a new file time
  writeChampion(run, 5);
  EXPECT_EQ(status()["flight"], 2);
  EXPECT_EQ(nlohmann::json::parse(get(c, "/api/flight")->body)["generation"], 5);
  EXPECT_EQ(flown, 2);

  const auto page = get(c, "/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("\"live\":true"), std::string::npos);
  const auto data = nlohmann::json::parse(get(c, "/api/data")->body);
  EXPECT_EQ(data["runs"].size(), 1u);

  // a taken port is refused with the reason
  report::LiveServerOptions same = o;
  same.port = server.port();
  EXPECT_THROW(report::LiveServer(same, [](const std::string&) { return std::string(); }),
               std::runtime_error);
}

// a page on another origin that rebinds its name to 127.0.0.1 sends its own Host: refused; idle
// connections hold a worker only for the read time-out and do not starve the page
TEST(LiveServer, AnswersItsOwnHostOnly) {
  const auto run = fakeRun("host", 2);
  report::LiveServerOptions o;
  o.sources.run_dirs = {run.string()};
  report::LiveServer server(o, [](const std::string&) { return std::string(kTelemetryHeader); });
  httplib::Client c("127.0.0.1", server.port());
  auto own = c.Get("/api/data");
  ASSERT_TRUE(own);
  EXPECT_EQ(own->status, 200);
  auto rebound =
      c.Get("/api/data", {{"Host", "attacker.example:" + std::to_string(server.port())}});
  ASSERT_TRUE(rebound);
  EXPECT_EQ(rebound->status, 403);
  EXPECT_EQ(rebound->body.find("generations"), std::string::npos);
  auto named = c.Get("/api/status", {{"Host", "localhost:" + std::to_string(server.port())}});
  ASSERT_TRUE(named);
  EXPECT_EQ(named->status, 200);
}

int connectWithPartialRequest(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return -1;
  const char partial[] = "GET /api/status HTTP/1.1\r\n";  // and never the rest
  if (::send(fd, partial, sizeof partial - 1, 0) <= 0) return -1;
  return fd;
}

// true while the server keeps the connection open (no end of stream, no bytes, no error)
bool stillOpen(int fd) {
  char byte;
  const auto n = ::recv(fd, &byte, 1, MSG_DONTWAIT);
  return n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK);
}

// Idle clients hold a worker each (more of them than httplib's default pool has workers); a
// new client is answered while every one of them is still connected, so it did not wait for
// their time-outs. The order of events is asserted, not a duration.
TEST(LiveServer, ANewClientIsAnsweredWhileIdleClientsHoldTheirConnections) {
  const auto run = fakeRun("idle", 2);
  report::LiveServerOptions o;
  o.sources.run_dirs = {run.string()};
  o.client_read_timeout_s = 120;  // far beyond the test: starved, the new client would wait
  report::LiveServer server(o, [](const std::string&) { return std::string(kTelemetryHeader); });
  std::vector<int> idle;
  for (int i = 0; i < 12; ++i) {
    idle.push_back(connectWithPartialRequest(server.port()));
    ASSERT_GE(idle.back(), 0);
  }
  httplib::Client fresh("127.0.0.1", server.port());
  fresh.set_read_timeout(300, 0);
  const auto status = fresh.Get("/api/status");
  ASSERT_TRUE(status);
  EXPECT_EQ(status->status, 200);
  for (const int fd : idle) {
    EXPECT_TRUE(stillOpen(fd)) << "an idle client was cut before the new one was answered";
    ::close(fd);
  }
}

// A client that never finishes its request loses its connection: the server ends it.
TEST(LiveServer, AClientThatNeverFinishesItsRequestIsCutOff) {
  const auto run = fakeRun("cut", 2);
  report::LiveServerOptions o;
  o.sources.run_dirs = {run.string()};
  o.client_read_timeout_s = 1;
  report::LiveServer server(o, [](const std::string&) { return std::string(kTelemetryHeader); });
  const int fd = connectWithPartialRequest(server.port());
  ASSERT_GE(fd, 0);
  timeval guard{};
  guard.tv_sec = 120;  // only so that a broken server fails the test instead of hanging it
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &guard, sizeof guard);
  char buffer[512];
  ssize_t n;
  std::string answer;
  while ((n = ::recv(fd, buffer, sizeof buffer, 0)) > 0) answer.append(buffer, buffer + n);
  EXPECT_EQ(n, 0) << "the server kept the connection (recv: " << std::strerror(errno) << ")";
  EXPECT_EQ(answer.find("200 OK"), std::string::npos) << "half a request was answered";
  ::close(fd);
}

// a champion.json that never ends (here /dev/zero) is read up to a bound and refused; the page's
// status keeps answering meanwhile
TEST(LiveServer, AnEndlessChampionFileIsRefusedAndTheStatusKeepsAnswering) {
  const auto run = fakeRun("endless", 2);
  fs::create_symlink("/dev/zero", run / "champion.json");
  report::LiveServerOptions o;
  o.sources.run_dirs = {run.string()};
  int flown = 0;
  report::LiveServer server(o, [&flown](const std::string&) {
    ++flown;
    return std::string(kTelemetryHeader);
  });
  httplib::Client c("127.0.0.1", server.port());
  c.set_read_timeout(300, 0);
  std::thread slow([&] {
    const auto data = c.Get("/api/data");  // the page's data holds the champion's network
    ASSERT_TRUE(data);
    EXPECT_EQ(data->status, 500);
    EXPECT_NE(data->body.find("larger than"), std::string::npos) << data->body;
  });
  // unbounded, the read would hold the state lock for good and this request would never end
  httplib::Client other("127.0.0.1", server.port());
  other.set_read_timeout(300, 0);
  const auto status = other.Get("/api/status");
  ASSERT_TRUE(status);
  EXPECT_EQ(status->status, 200);
  slow.join();
  EXPECT_EQ(flown, 0);
}

TEST(LiveServer, AFlightThatFailsIsAnErrorNotACrash) {
  const auto run = fakeRun("fail", 1);
  writeChampion(run, 1);
  report::LiveServerOptions o;
  o.sources.run_dirs = {run.string()};
  report::LiveServer server(
      o, [](const std::string&) -> std::string { throw std::runtime_error("the FC is gone"); });
  httplib::Client c("127.0.0.1", server.port());
  const auto r = get(c, "/api/flight");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 500);
  EXPECT_NE(r->body.find("the FC is gone"), std::string::npos);
}

}  // namespace
