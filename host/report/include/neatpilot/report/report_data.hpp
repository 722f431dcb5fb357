// What the report page shows, gathered from run directories and telemetry files into one JSON
// document: the files' own text (the page parses it), the champion, and the champion's flight
// thinned to a rate a browser draws quickly.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace report {

struct ReportSources {
  std::vector<std::string> run_dirs;
  std::vector<std::string> telemetry_files;  // extra flights for the replay
  std::vector<std::string> response_files;   // fc-response --json outputs to overlay
  double telemetry_hz = 50;                  // rows kept per second of flight
  std::string title;
};

/// One run directory as the page reads it. Throws host::UsageError when `dir` holds no run, and
/// std::runtime_error naming the file when one is unreadable or malformed.
nlohmann::json runJson(const std::string& dir, double telemetry_hz);

/// One `fc-response --json` file as the page draws it: its name, FC, mode and axes. Throws
/// std::runtime_error naming the file and what is missing when it is not such a file.
nlohmann::json responseFileJson(const std::string& file);

/// Every run, flight and FC response of `sources`, with `live` telling the page to poll its server
/// (and a directory whose run has not begun left out rather than refused).
nlohmann::json reportJson(const ReportSources& sources, bool live);

/// Telemetry CSV with at most `hz` rows a second (the first and last rows always kept).
/// Throws std::runtime_error when the text is not neatpilot telemetry.
std::string thinTelemetry(const std::string& csv, double hz, const std::string& where);

/// Rows of generations.csv in `dir` (0 when it has none yet): what the live page polls.
int generationsWritten(const std::string& dir);

}  // namespace report
