#include "neatpilot/hil/blackbox/blackbox_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "neatpilot/sim/units.hpp"

namespace hil::blackbox {
namespace {

constexpr double kDshotLow = 48, kDshotHigh = 2047;

std::int32_t rounded(double v) {
  if (!std::isfinite(v)) return 0;
  constexpr double lo = std::numeric_limits<std::int32_t>::min();
  constexpr double hi = std::numeric_limits<std::int32_t>::max();
  return static_cast<std::int32_t>(std::lround(std::clamp(v, lo, hi)));
}

// blackbox_decode's column name for a field, in its default units
std::string csvColumn(const std::string& field) {
  if (field == "time") return "time (us)";
  if (field == "vbatLatest") return "vbatLatest (V)";
  return field;
}

}  // namespace

std::array<double, 4> rcCommandFromChannels(double roll_us, double pitch_us, double throttle_us,
                                            double yaw_us, int mincheck_us) {
  const auto stick = [](double us) { return std::clamp(us - 1500.0, -500.0, 500.0); };
  const double span = 2000.0 - mincheck_us;
  const double throttle =
      (std::clamp(throttle_us, double(mincheck_us), 2000.0) - mincheck_us) * 1000.0 / span;
  // Betaflight turns the yaw stick around: right yaw is a negative command
  return {stick(roll_us), stick(pitch_us), -stick(yaw_us), 1000.0 + throttle};
}

BlackboxRecorder::BlackboxRecorder(std::ostream& log, std::ostream* csv, RecorderSpec spec)
    : log_(log), csv_(csv), spec_(std::move(spec)) {}

void BlackboxRecorder::begin(bool fc_detail) {
  LogContents contents;
  contents.pid_terms = contents.setpoint = contents.gyro_unfiltered = fc_detail;
  if (spec_.firmware_from) {
    auto fw = spec_.firmware_from->firmwareIdentity();
    auto& h = spec_.header;
    if (!fw.revision.empty()) h.firmware_revision = fw.revision;
    if (!fw.board.empty()) h.board_information = fw.board;
    fw.settings.insert(fw.settings.end(), h.settings.begin(), h.settings.end());
    h.settings = std::move(fw.settings);
  }
  writer_.emplace(log_, spec_.header, contents, spec_.rate_denom, spec_.i_interval_loops);
  exact_.reserve(writer_->fields().size());
  rounded_.resize(writer_->fields().size());
  if (csv_) {
    std::string header;
    for (const auto& f : writer_->fields()) {
      if (!header.empty()) header += ", ";
      header += csvColumn(f.name);
    }
    *csv_ << header << "\n";
  }
}

void BlackboxRecorder::fill(const FcLoopRow& row) {
  auto& v = exact_;
  v.clear();
  const auto push3 = [&v](const sim::Vec3& x, double scale) {
    for (int i = 0; i < 3; ++i) v.push_back(x[i] * scale);
  };
  v.push_back(iteration_);
  v.push_back(std::round(row.time_s * 1e6));
  const auto* d = row.detail;
  if (d) {
    for (int term = 0; term < 4; ++term) {
      for (int axis = 0; axis < 3; ++axis) v.push_back(d->pid[axis][term]);
    }
  }
  const auto rc = d ? rcCommandFromChannels(d->rc_aetr_us[0], d->rc_aetr_us[1], d->rc_aetr_us[2],
                                            d->rc_aetr_us[3], spec_.mincheck_us)
                    : rcCommandFromChannels(row.rc_aetr_us[0], row.rc_aetr_us[1], row.rc_aetr_us[2],
                                            row.rc_aetr_us[3], spec_.mincheck_us);
  v.insert(v.end(), rc.begin(), rc.end());
  if (d) {
    v.insert(v.end(), d->setpoint_dps.begin(), d->setpoint_dps.end());
    v.push_back(d->mixer_throttle * 1000.0);
  }
  v.push_back(row.sensors.battery_v * 100.0);
  const auto& gyro = row.sensors.imu.gyro_radps;
  push3(d ? d->gyro_filtered_radps : gyro, sim::kRadToDeg);
  if (d) push3(gyro, sim::kRadToDeg);
  push3(row.sensors.imu.specific_force_mps2, spec_.header.acc_1g / sim::kStandardGravity);
  for (double m : row.output.motors) {
    v.push_back(kDshotLow + std::clamp(m, 0.0, 1.0) * (kDshotHigh - kDshotLow));
  }
  push3(row.truth.position_m, 100.0);
  push3(row.truth.velocity_mps, 100.0);
  push3(row.truth.wind_mps, 100.0);
}

void BlackboxRecorder::recordFcLoop(const FcLoopRow& row) {
  if (!writer_) begin(row.detail != nullptr);
  fill(row);
  if (exact_.size() != rounded_.size()) {
    throw std::logic_error("blackbox recorder: the FC's detail came and went during a flight");
  }
  std::transform(exact_.begin(), exact_.end(), rounded_.begin(), rounded);
  const auto logged = writer_->framesWritten();
  writer_->writeLoop(rounded_);
  ++iteration_;
  if (!csv_ || writer_->framesWritten() == logged) return;
  line_.clear();
  const auto& fields = writer_->fields();
  char cell[32];
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i < 2) {
      std::snprintf(cell, sizeof cell, "%s%d", i ? ", " : "", rounded_[i]);
    } else if (fields[i].name == "vbatLatest") {
      std::snprintf(cell, sizeof cell, ", %.4f", exact_[i] / 100.0);
    } else {
      std::snprintf(cell, sizeof cell, ", %.3f", exact_[i]);
    }
    line_ += cell;
  }
  line_ += '\n';
  *csv_ << line_;
}

void BlackboxRecorder::finish() {
  if (!writer_) begin(false);  // a flight without a loop still gets a log the tools can open
  writer_->finish();
  log_.flush();
  if (csv_) csv_->flush();
}

}  // namespace hil::blackbox
