#include "neatpilot/report/report_data.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "neatpilot/host/fc/fc_address.hpp"
#include "neatpilot/host/pilots/pilot_file.hpp"
#include "neatpilot/host/training/run_directory.hpp"
#include "neatpilot/neat/genome_json.hpp"

namespace report {
namespace {

namespace fs = std::filesystem;

nlohmann::json jsonFile(const fs::path& p) {
  try {
    return nlohmann::json::parse(host::readFileText(p.string(), host::kMaxPilotBytes));
  } catch (const nlohmann::json::parse_error& e) {
    throw std::runtime_error(p.string() + ": not JSON (" + e.what() + ")");
  }
}

std::string runName(const fs::path& dir) {
  const auto clean = dir.lexically_normal();
  const auto name = (clean.has_filename() ? clean : clean.parent_path()).filename().string();
  return name.empty() ? clean.string() : name;
}

// a number where a file of `what` must have one
void requireNumber(const nlohmann::json& j, const char* key, const std::string& what) {
  if (!j.is_object() || !j.contains(key) || !j.at(key).is_number()) {
    throw std::runtime_error(what + " has no number '" + key + "'");
  }
}

}  // namespace

nlohmann::json responseFileJson(const std::string& file) {
  if (!fs::exists(file)) throw host::UsageError(file + ": no such fc-response file");
  const auto j = jsonFile(file);
  const auto where = file + ": not an fc-response --json file: ";
  if (!j.is_object() || !j.contains("axes") || !j["axes"].is_object() || j["axes"].empty()) {
    throw std::runtime_error(where + "it has no \"axes\" object");
  }
  for (const auto& [axis, a] : j["axes"].items()) {
    const auto what = where + "axis " + axis;
    if (!a.is_object() || !a.contains("frequency_response") ||
        !a["frequency_response"].is_array()) {
      throw std::runtime_error(what + " has no \"frequency_response\" list");
    }
    for (const auto& band : a["frequency_response"]) {
      for (const char* key : {"hz", "gain_db", "phase_deg", "coherence"}) {
        requireNumber(band, key, what + "'s band");
      }
    }
    if (!a.contains("step")) throw std::runtime_error(what + " has no \"step\"");
    for (const char* key : {"delay_ms", "rise_ms", "overshoot_pct", "settle_ms"}) {
      requireNumber(a["step"], key, what + "'s step");
    }
    // files written before the step's trace was recorded have the figures only
    if (a.contains("step_response")) {
      const auto& t = a["step_response"];
      requireNumber(t, "dt_ms", what + "'s step_response");
      if (!t.contains("normalised") || !t["normalised"].is_array()) {
        throw std::runtime_error(what + "'s step_response has no \"normalised\" list");
      }
      for (const auto& v : t["normalised"]) {
        if (!v.is_number()) throw std::runtime_error(what + "'s step_response holds a non-number");
      }
    }
  }
  // shown as text on the page; a file without them still draws
  const auto text = [&](const char* key) {
    return j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string("?");
  };
  return {{"name", fs::path(file).filename().string()},
          {"fc", text("fc")},
          {"mode", text("mode")},
          {"axes", j["axes"]}};
}

std::string thinTelemetry(const std::string& csv, double hz, const std::string& where) {
  std::istringstream in(csv);
  std::string header;
  std::getline(in, header);
  if (header.rfind("time_s,x_m,y_m,z_m,", 0) != 0) {
    throw neat::FormatError(where +
                            ": not a neatpilot telemetry file (its header is not "
                            "time_s,x_m,y_m,z_m,...)");
  }
  std::string out = header + "\n", line, last;
  const double period = hz > 0 ? 1.0 / hz : 0;
  double next = -1;
  bool last_kept = true;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    double t = 0;
    try {
      t = std::stod(line.substr(0, line.find(',')));
    } catch (const std::exception&) {
      throw neat::FormatError(where + ": a row's time is not a number: " + line.substr(0, 40));
    }
    last_kept = t + 1e-9 >= next;
    if (last_kept) {
      out += line + "\n";
      next = t + period;
    }
    last = line;
  }
  if (!last_kept && !last.empty()) out += last + "\n";
  return out;
}

int generationsWritten(const std::string& dir) {
  std::ifstream in(host::RunDirectory(dir).generations());
  if (!in) return 0;
  int lines = 0;
  for (std::string line; std::getline(in, line);) lines += line.empty() ? 0 : 1;
  return std::max(0, lines - 1);
}

nlohmann::json runJson(const std::string& dir, double telemetry_hz) {
  const host::RunDirectory run(dir);
  if (!fs::exists(run.config()) || !fs::exists(run.generations())) {
    throw host::UsageError(dir + " holds no neatpilot run (no config.ini and generations.csv)");
  }
  nlohmann::json j{{"name", runName(dir)}, {"dir", dir}};
  j["config_ini"] = host::readFileText(run.config().string());
  const auto generations = host::readFileText(run.generations().string());
  if (generations.rfind("generation,", 0) != 0) {
    throw std::runtime_error(run.generations().string() + ": not a neatpilot generations file");
  }
  j["generations_csv"] = generations;
  j["timing_csv"] = fs::exists(run.timing()) ? host::readFileText(run.timing().string()) : "";
  // a hybrid run's re-flights on its bench FCs
  j["reflights_csv"] =
      fs::exists(run.reflights()) ? host::readFileText(run.reflights().string()) : "";
  j["champion"] = fs::exists(run.champion()) ? jsonFile(run.champion()) : nlohmann::json();
  j["summary"] = fs::exists(run.summary()) ? jsonFile(run.summary()) : nlohmann::json();
  const auto telemetry = run.championTelemetry();
  j["telemetry_csv"] = fs::exists(telemetry) ? thinTelemetry(host::readFileText(telemetry.string()),
                                                             telemetry_hz, telemetry.string())
                                             : "";
  return j;
}

nlohmann::json reportJson(const ReportSources& sources, bool live) {
  nlohmann::json runs = nlohmann::json::array(), flights = nlohmann::json::array();
  for (const auto& dir : sources.run_dirs) {
    // a live page may be asked for before the run has written its first files
    if (live && !fs::exists(host::RunDirectory(dir).generations())) continue;
    runs.push_back(runJson(dir, sources.telemetry_hz));
  }
  for (const auto& file : sources.telemetry_files) {
    if (!fs::exists(file)) throw host::UsageError(file + ": no such telemetry file");
    flights.push_back(
        {{"name", fs::path(file).filename().string()},
         {"telemetry_csv", thinTelemetry(host::readFileText(file), sources.telemetry_hz, file)}});
  }
  nlohmann::json responses = nlohmann::json::array();
  for (const auto& file : sources.response_files) responses.push_back(responseFileJson(file));
  std::string title = sources.title;
  if (title.empty()) {
    title = "neatpilot";
    for (std::size_t i = 0; i < runs.size() && i < 3; ++i) {
      title += (i ? ", " : ": ") + runs[i]["name"].get<std::string>();
    }
    if (runs.size() > 3) title += " and " + std::to_string(runs.size() - 3) + " more";
    if (runs.empty()) title += ": FC response";
  }
  return {{"format", "neatpilot-report"},
          {"version", 1},
          {"live", live},
          {"title", title},
          {"runs", runs},
          {"flights", flights},
          {"responses", responses}};
}

}  // namespace report
