// A flight's Betaflight blackbox log (and blackbox_decode's CSV of it) as files: the header
// from the FC that flew (the virtual FC's tune, or what the firmware reported over MSP), the
// frames from the session's FC loops. Written through temporaries renamed at the end, so that
// a failed write leaves no half file that looks whole.
#pragma once

#include <fstream>
#include <memory>
#include <string>

#include "neatpilot/hil/blackbox/blackbox_recorder.hpp"
#include "neatpilot/hil/session/session.hpp"
#include "neatpilot/host/config/config.hpp"

namespace host {

/// The recorder's header and rate for flights on `backend`, from `config`; the firmware's
/// identity is asked of the backend when the flight begins.
hil::blackbox::RecorderSpec blackboxSpecFor(const Config& config, const hil::FcBackend& backend);

class BlackboxFiles {
 public:
  /// `csv_path` may be empty. Throws std::runtime_error when a file cannot be created.
  BlackboxFiles(const std::string& log_path, const std::string& csv_path,
                hil::blackbox::RecorderSpec spec);
  ~BlackboxFiles();
  BlackboxFiles(const BlackboxFiles&) = delete;
  BlackboxFiles& operator=(const BlackboxFiles&) = delete;

  hil::TelemetrySink& sink() { return *recorder_; }
  /// Ends the log and puts the files in place; throws std::runtime_error naming the file when a
  /// write failed (a full disk), leaving none of them.
  void finish();
  std::size_t frames() const { return recorder_->frames(); }

 private:
  std::string log_path_, csv_path_;
  std::ofstream log_, csv_;
  std::unique_ptr<hil::blackbox::BlackboxRecorder> recorder_;
  bool finished_ = false;
};

/// Both sinks get every row and every FC loop (either may be null).
class TelemetryTee final : public hil::TelemetrySink {
 public:
  TelemetryTee(hil::TelemetrySink* a, hil::TelemetrySink* b) : a_(a), b_(b) {}
  void record(const hil::TelemetryRow& row) override {
    if (a_) a_->record(row);
    if (b_) b_->record(row);
  }
  bool recordsFcLoops() const override {
    return (a_ && a_->recordsFcLoops()) || (b_ && b_->recordsFcLoops());
  }
  void recordFcLoop(const hil::FcLoopRow& row) override {
    if (a_ && a_->recordsFcLoops()) a_->recordFcLoop(row);
    if (b_ && b_->recordsFcLoops()) b_->recordFcLoop(row);
  }

 private:
  hil::TelemetrySink* a_;
  hil::TelemetrySink* b_;
};

}  // namespace host
