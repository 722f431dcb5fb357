// A Betaflight blackbox log (.bbl) written as Betaflight writes one: the header of "H name:value"
// lines that defines every field (name, sign, predictor and encoding for I- and P-frames), then
// an I-frame every `i_interval` FC loops and a P-frame every `p_interval` loops between them,
// each field stored as the difference from its predictor, and an end-of-log event. One table of
// fields drives both the header and the encoder, so they cannot disagree. Betaflight's own
// tools (blackbox_decode, Blackbox Explorer) read it.
#pragma once

#include <array>
#include <cstdint>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "neatpilot/hil/blackbox/blackbox_encoding.hpp"

namespace hil::blackbox {

/// One field of the main (I and P) frames.
struct FieldDef {
  std::string name;
  bool is_signed;
  Predictor i_predictor;
  Encoding i_encoding;
  Predictor p_predictor;
  Encoding p_encoding;
};

/// What a log records besides the fields every log has (loop iteration, time, rcCommand,
/// gyro, accelerometer, motors).
struct LogContents {
  bool pid_terms = false;        // axisP/I/D/F: the FC's PID terms, where it exposes them
  bool setpoint = false;         // setpoint[0..3]: the rate setpoints and the mixer's throttle
  bool gyro_unfiltered = false;  // gyroUnfilt: the gyro before the FC's filters
  bool battery = true;           // vbatLatest
  bool simulator_truth = true;   // neatpilot's own: position, velocity and wind (cm, cm/s)
};

/// The main frames' fields, in Betaflight's order, then the simulator's.
std::vector<FieldDef> mainFields(const LogContents& contents);

/// One FC loop's values, in the fields' units (see mainFields): index i is field i.
using FrameValues = std::vector<std::int32_t>;

/// The header's settings: what the tools show and use (units, scales, the FC's tune).
struct LogHeader {
  std::string firmware_revision;  // "Betaflight 2025.12.6 (hash) TARGET"
  std::string board_information;
  std::string craft_name;
  int looptime_us = 1000;
  int motor_output_low = 48, motor_output_high = 2047;  // the motor fields' range
  int min_throttle = 1000, max_throttle = 2000;
  int acc_1g = 2048;
  int vbat_ref = 1680;  // centivolts
  /// further "name:value" lines (the FC's PID gains, rates and filters), in this order
  std::vector<std::pair<std::string, std::string>> settings;
};

class LogWriter {
 public:
  /// Writes the header. `p_interval` is Betaflight's blackbox rate denominator: a frame every
  /// so many FC loops; an I-frame comes every `i_interval` loops (made a multiple of it).
  LogWriter(std::ostream& out, LogHeader header, LogContents contents, int p_interval,
            int i_interval);

  /// One FC loop; logged when the loop falls on the log's rate. `values` in mainFields order,
  /// loop iteration and time included (the loop iteration must count every FC loop from 0).
  void writeLoop(const FrameValues& values);
  /// The end-of-log event. Idempotent; the stream is flushed.
  void finish();

  const std::vector<FieldDef>& fields() const { return fields_; }
  std::size_t framesWritten() const { return frames_; }
  int pInterval() const { return p_interval_; }

 private:
  void writeHeader(const LogHeader& h);
  void encode(bool intra, const FrameValues& v);
  std::int32_t predicted(std::size_t field, bool intra, const FrameValues& v) const;

  std::ostream& out_;
  std::vector<FieldDef> fields_;
  int p_interval_, i_interval_;
  int motor_low_, vbat_ref_, min_throttle_;
  std::size_t motor0_ = 0;
  FrameValues previous_, previous2_;
  std::vector<std::int32_t> residuals_;
  std::string bytes_;
  std::size_t frames_ = 0;
  bool finished_ = false;
};

}  // namespace hil::blackbox
