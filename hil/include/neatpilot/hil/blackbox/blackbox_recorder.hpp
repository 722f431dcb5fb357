// A flight's FC loops as a Betaflight blackbox log, and optionally as the CSV that Betaflight's
// blackbox_decode would print for it (the same columns, the values before they are rounded to
// the log's integers). Units are Betaflight's: rcCommand as its sticks (+-500, throttle
// 1000..2000), setpoints in deg/s (setpoint[3] the mixer's throttle x 1000), gyro in deg/s,
// accelerometer in acc_1G per g, motors as DShot values, battery in centivolts; body axes
// FLU, which are Betaflight's signs (roll right, pitch nose down, yaw left positive). The
// simulator's truth follows in cm and cm/s, world ENU.
#pragma once

#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "neatpilot/hil/blackbox/blackbox_log.hpp"
#include "neatpilot/hil/session/session.hpp"

namespace hil::blackbox {

struct RecorderSpec {
  LogHeader header;
  // asked for its firmwareIdentity() at the first loop (after start()): its revision, board and
  // tune take the header's place where it reports them
  const FcBackend* firmware_from = nullptr;
  int rate_denom = 1;         // a frame every so many FC exchanges
  int i_interval_loops = 32;  // an I-frame every so many (rounded to a multiple of rate_denom)
  int mincheck_us = 1050;     // the FC's throttle stick floor: rcCommand[3]'s scale
};

/// Betaflight's rcCommand from RC channels (AETR, microseconds): roll, pitch, yaw, throttle.
std::array<double, 4> rcCommandFromChannels(double roll_us, double pitch_us, double throttle_us,
                                            double yaw_us, int mincheck_us);

class BlackboxRecorder final : public TelemetrySink {
 public:
  /// `csv` (may be null) gets blackbox_decode's columns. The log's fields are chosen at the
  /// first loop: PID terms, setpoints and the unfiltered gyro where the FC shows them.
  BlackboxRecorder(std::ostream& log, std::ostream* csv, RecorderSpec spec);

  void record(const TelemetryRow& /*row*/) override {}
  bool recordsFcLoops() const override { return true; }
  void recordFcLoop(const FcLoopRow& row) override;
  /// Ends the log (and flushes both streams). Idempotent.
  void finish();
  std::size_t frames() const { return writer_ ? writer_->framesWritten() : 0; }

 private:
  void begin(bool fc_detail);
  void fill(const FcLoopRow& row);

  std::ostream& log_;
  std::ostream* csv_;
  RecorderSpec spec_;
  std::optional<LogWriter> writer_;
  std::vector<double> exact_;  // this loop's values before rounding, in the log's fields' order
  FrameValues rounded_;
  std::uint32_t iteration_ = 0;
  std::string line_;
};

}  // namespace hil::blackbox
