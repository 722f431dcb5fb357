// Telemetry rows as CSV: to a file, flushed as it goes so that a flight cut short keeps its
// rows, or to a string (the live report's flight).
#pragma once

#include <fstream>
#include <ostream>
#include <sstream>
#include <string>

#include "neatpilot/hil/session/session.hpp"

namespace host {

/// The header line (with its newline) and one row, as every telemetry CSV has them.
const char* telemetryCsvHeader();
void writeTelemetryCsvRow(std::ostream& out, const hil::TelemetryRow& row);

class TelemetryText final : public hil::TelemetrySink {
 public:
  TelemetryText() { text_ << telemetryCsvHeader(); }
  void record(const hil::TelemetryRow& row) override { writeTelemetryCsvRow(text_, row); }
  std::string text() const { return text_.str(); }

 private:
  std::ostringstream text_;
};

class TelemetryCsv final : public hil::TelemetrySink {
 public:
  /// Throws std::runtime_error when the file cannot be created.
  explicit TelemetryCsv(const std::string& path);
  void record(const hil::TelemetryRow& row) override;
  /// Flushes; throws std::runtime_error naming the file when any write failed (a full disk).
  void finish();
  std::size_t rows() const { return rows_; }

 private:
  std::ofstream out_;
  std::string path_;
  std::size_t rows_ = 0;
};

}  // namespace host
