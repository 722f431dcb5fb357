// Telemetry rows to a CSV file, flushed as it goes so that a flight cut short keeps its rows.
#pragma once

#include <fstream>
#include <string>

#include "neatpilot/hil/session.hpp"

namespace host {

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
