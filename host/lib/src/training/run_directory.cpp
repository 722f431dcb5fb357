#include "neatpilot/host/training/run_directory.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "neatpilot/host/pilots/pilot_file.hpp"

namespace host {
namespace {

namespace fs = std::filesystem;

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

template <class Row>
struct Column {
  std::string_view name;
  std::string (*value)(const Row&);
};

// generations.csv, in order
constexpr Column<GenerationRow> kGenerationColumns[] = {
    {"generation", [](const GenerationRow& r) { return std::to_string(r.generation); }},
    {"best_fitness", [](const GenerationRow& r) { return num(r.best_fitness); }},
    {"mean_fitness", [](const GenerationRow& r) { return num(r.mean_fitness); }},
    {"median_fitness", [](const GenerationRow& r) { return num(r.median_fitness); }},
    {"completed", [](const GenerationRow& r) { return std::to_string(r.tally.completed); }},
    {"succeeded", [](const GenerationRow& r) { return std::to_string(r.tally.succeeded); }},
    {"crashes", [](const GenerationRow& r) { return std::to_string(r.tally.crashes); }},
    {"boundary_exits",
     [](const GenerationRow& r) { return std::to_string(r.tally.boundary_exits); }},
    {"deflection_events",
     [](const GenerationRow& r) { return std::to_string(r.tally.deflection_events); }},
    {"alignment_events",
     [](const GenerationRow& r) { return std::to_string(r.tally.alignment_events); }},
    {"mean_complexity", [](const GenerationRow& r) { return num(r.mean_complexity); }},
    {"best_complexity", [](const GenerationRow& r) { return std::to_string(r.best_complexity); }},
    {"species", [](const GenerationRow& r) { return std::to_string(r.species); }},
    {"compatibility_threshold",
     [](const GenerationRow& r) { return num(r.compatibility_threshold); }},
    {"evaluations", [](const GenerationRow& r) { return std::to_string(r.evaluations); }},
    {"validation_fitness",
     [](const GenerationRow& r) { return r.validated ? num(r.validation_fitness) : ""; }},
    {"validation_succeeded",
     [](const GenerationRow& r) {
       return r.validated ? std::to_string(r.validation_succeeded) : "";
     }},
    {"validation_completed",
     [](const GenerationRow& r) {
       return r.validated ? std::to_string(r.validation_completed) : "";
     }},
    {"species_sizes", [](const GenerationRow& r) { return r.species_sizes; }},
    {"species_ages", [](const GenerationRow& r) { return r.species_ages; }},
    {"species_ids", [](const GenerationRow& r) { return r.species_ids; }},
};

constexpr Column<TimingRow> kTimingColumns[] = {
    {"generation", [](const TimingRow& r) { return std::to_string(r.generation); }},
    {"wall_s", [](const TimingRow& r) { return num(r.wall_s); }},
    {"episodes_per_s", [](const TimingRow& r) { return num(r.episodes_per_s); }},
};

constexpr Column<ReflightRow> kReflightColumns[] = {
    {"generation", [](const ReflightRow& r) { return std::to_string(r.generation); }},
    {"rank", [](const ReflightRow& r) { return std::to_string(r.rank); }},
    {"genome_id", [](const ReflightRow& r) { return std::to_string(r.genome_id); }},
    {"loopback_fitness", [](const ReflightRow& r) { return num(r.loopback_fitness); }},
    {"bench_fitness", [](const ReflightRow& r) { return num(r.bench_fitness); }},
    {"gap", [](const ReflightRow& r) { return num(r.bench_fitness - r.loopback_fitness); }},
    {"episodes", [](const ReflightRow& r) { return std::to_string(r.episodes); }},
    {"bench_completed", [](const ReflightRow& r) { return std::to_string(r.bench_completed); }},
    {"bench_succeeded", [](const ReflightRow& r) { return std::to_string(r.bench_succeeded); }},
    {"bench_fcs", [](const ReflightRow& r) { return r.bench_fcs; }},
};

template <class Row, std::size_t N>
std::string headerOf(const Column<Row> (&columns)[N]) {
  std::string line;
  for (const auto& c : columns) (line += line.empty() ? "" : ",") += c.name;
  return line;
}

template <class Row, std::size_t N>
std::string rowOf(const Column<Row> (&columns)[N], const Row& row) {
  std::string line;
  for (std::size_t i = 0; i < N; ++i) (line += i ? "," : "") += columns[i].value(row);
  return line;
}

void appendLine(const fs::path& p, const std::string& line) {
  std::ofstream out(p, std::ios::app | std::ios::binary);
  out << line << "\n";
  out.flush();
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

// keeps the header and the rows of the first `done` generations; rows count generations from 1
void keepRows(const fs::path& p, int done, const std::string& head) {
  std::string kept = head + "\n";
  if (fs::exists(p)) {
    std::istringstream in(readFileText(p.string()));
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      if (std::stoi(line.substr(0, line.find(','))) <= done) kept += line + "\n";
    }
  }
  writeFileAtomically(p.string(), kept);
}

}  // namespace

std::string RunDirectory::generationsHeader() {
  return headerOf(kGenerationColumns);
}

std::string RunDirectory::timingHeader() {
  return headerOf(kTimingColumns);
}

std::string RunDirectory::reflightsHeader() {
  return headerOf(kReflightColumns);
}

std::string RunDirectory::format(const ReflightRow& row) {
  return rowOf(kReflightColumns, row);
}

std::string RunDirectory::format(const GenerationRow& row) {
  return rowOf(kGenerationColumns, row);
}

std::string RunDirectory::format(const TimingRow& row) {
  return rowOf(kTimingColumns, row);
}

void RunDirectory::startCsvFiles(bool with_reflights) const {
  writeFileAtomically(generations().string(), generationsHeader() + "\n");
  writeFileAtomically(timing().string(), timingHeader() + "\n");
  if (with_reflights) writeFileAtomically(reflights().string(), reflightsHeader() + "\n");
}

void RunDirectory::keepCsvRows(int done, bool with_reflights) const {
  keepRows(generations(), done, generationsHeader());
  keepRows(timing(), done, timingHeader());
  if (with_reflights) keepRows(reflights(), done, reflightsHeader());
}

void RunDirectory::append(const GenerationRow& row) const {
  appendLine(generations(), format(row));
}

void RunDirectory::append(const TimingRow& row) const {
  appendLine(timing(), format(row));
}

void RunDirectory::append(const ReflightRow& row) const {
  appendLine(reflights(), format(row));
}

}  // namespace host
