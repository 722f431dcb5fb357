#include "neatpilot/hil/blackbox/blackbox_log.hpp"

#include <algorithm>
#include <stdexcept>

namespace hil::blackbox {
namespace {

// the line every blackbox log begins with: the tools look for it to find a log in a file
constexpr const char* kLogStart = "H Product:Blackbox flight data recorder by Nicholas Sherlock\n";
constexpr char kEndOfLog[] = "End of log";  // with its terminating zero: 11 bytes
constexpr std::uint8_t kLogEndEvent = 255;

void addAxes(std::vector<FieldDef>& f, const char* name, int count, bool is_signed, Predictor ip,
             Encoding ie, Predictor pp, Encoding pe) {
  for (int i = 0; i < count; ++i) {
    f.push_back({std::string(name) + "[" + std::to_string(i) + "]", is_signed, ip, ie, pp, pe});
  }
}

std::string joined(const std::vector<FieldDef>& fields, auto&& part) {
  std::string s;
  for (const auto& f : fields) {
    if (!s.empty()) s += ',';
    s += part(f);
  }
  return s;
}

std::string number(auto e) {
  return std::to_string(static_cast<int>(e));
}

}  // namespace

std::vector<FieldDef> mainFields(const LogContents& c) {
  using P = Predictor;
  using E = Encoding;
  std::vector<FieldDef> f;
  f.push_back({"loopIteration", false, P::Zero, E::UnsignedVb, P::Increment, E::Null});
  f.push_back({"time", false, P::Zero, E::UnsignedVb, P::StraightLine, E::SignedVb});
  if (c.pid_terms) {
    addAxes(f, "axisP", 3, true, P::Zero, E::SignedVb, P::Previous, E::SignedVb);
    addAxes(f, "axisI", 3, true, P::Zero, E::SignedVb, P::Previous, E::Tag2_3S32);
    addAxes(f, "axisD", 3, true, P::Zero, E::SignedVb, P::Previous, E::SignedVb);
    addAxes(f, "axisF", 3, true, P::Zero, E::SignedVb, P::Previous, E::SignedVb);
  }
  addAxes(f, "rcCommand", 3, true, P::Zero, E::SignedVb, P::Previous, E::Tag8_4S16);
  f.push_back({"rcCommand[3]", false, P::Zero, E::UnsignedVb, P::Previous, E::Tag8_4S16});
  if (c.setpoint) addAxes(f, "setpoint", 4, true, P::Zero, E::SignedVb, P::Previous, E::Tag8_4S16);
  if (c.battery)
    f.push_back({"vbatLatest", false, P::VbatRef, E::Neg14Bit, P::Previous, E::Tag8_8Svb});
  addAxes(f, "gyroADC", 3, true, P::Zero, E::SignedVb, P::Average2, E::SignedVb);
  if (c.gyro_unfiltered) {
    addAxes(f, "gyroUnfilt", 3, true, P::Zero, E::SignedVb, P::Average2, E::SignedVb);
  }
  addAxes(f, "accSmooth", 3, true, P::Zero, E::SignedVb, P::Average2, E::SignedVb);
  f.push_back({"motor[0]", false, P::MinMotor, E::UnsignedVb, P::Average2, E::SignedVb});
  for (int i = 1; i < 4; ++i) {
    f.push_back({"motor[" + std::to_string(i) + "]", false, P::Motor0, E::SignedVb, P::Average2,
                 E::SignedVb});
  }
  if (c.simulator_truth) {
    addAxes(f, "simPosition", 3, true, P::Zero, E::SignedVb, P::Previous, E::SignedVb);
    addAxes(f, "simVelocity", 3, true, P::Zero, E::SignedVb, P::Previous, E::SignedVb);
    addAxes(f, "simWind", 3, true, P::Zero, E::SignedVb, P::Previous, E::SignedVb);
  }
  return f;
}

LogWriter::LogWriter(std::ostream& out, LogHeader header, LogContents contents, int p_interval,
                     int i_interval)
    : out_(out),
      fields_(mainFields(contents)),
      p_interval_(std::max(1, p_interval)),
      i_interval_(std::max(p_interval_, i_interval / p_interval_ * p_interval_)),
      motor_low_(header.motor_output_low),
      vbat_ref_(header.vbat_ref),
      min_throttle_(header.min_throttle) {
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    if (fields_[i].name == "motor[0]") motor0_ = i;
  }
  residuals_.reserve(fields_.size());
  bytes_.reserve(16 * fields_.size());
  writeHeader(header);
}

void LogWriter::writeHeader(const LogHeader& h) {
  std::string s = kLogStart;
  const auto line = [&s](const std::string& name, const std::string& value) {
    s += "H " + name + ":" + value + "\n";
  };
  line("Data version", "2");
  line("I interval", std::to_string(i_interval_));
  // "1/N": a frame every N loops, as both Betaflight readers take it
  line("P interval", "1/" + std::to_string(p_interval_));
  line("P ratio", std::to_string(i_interval_ / p_interval_));
  line("Field I name", joined(fields_, [](const FieldDef& f) { return f.name; }));
  line("Field I signed",
       joined(fields_, [](const FieldDef& f) { return f.is_signed ? "1" : "0"; }));
  line("Field I predictor",
       joined(fields_, [](const FieldDef& f) { return number(f.i_predictor); }));
  line("Field I encoding", joined(fields_, [](const FieldDef& f) { return number(f.i_encoding); }));
  line("Field P predictor",
       joined(fields_, [](const FieldDef& f) { return number(f.p_predictor); }));
  line("Field P encoding", joined(fields_, [](const FieldDef& f) { return number(f.p_encoding); }));
  // "Cleanflight": what Betaflight wrote here for years; the readers key their units on it
  line("Firmware type", "Cleanflight");
  line("Firmware revision", h.firmware_revision);
  line("Board information", h.board_information);
  line("Craft name", h.craft_name);
  line("looptime", std::to_string(h.looptime_us));
  line("gyro_sync_denom", "1");
  line("pid_process_denom", "1");
  line("minthrottle", std::to_string(h.min_throttle));
  line("maxthrottle", std::to_string(h.max_throttle));
  line("motorOutput",
       std::to_string(h.motor_output_low) + "," + std::to_string(h.motor_output_high));
  line("gyro_scale", "0x3f800000");  // 1.0f: the gyro fields are in deg/s
  line("acc_1G", std::to_string(h.acc_1g));
  line("vbatref", std::to_string(h.vbat_ref));
  for (const auto& [name, value] : h.settings) line(name, value);
  out_ << s;
}

std::int32_t LogWriter::predicted(std::size_t i, bool intra, const FrameValues& v) const {
  const Predictor p = intra ? fields_[i].i_predictor : fields_[i].p_predictor;
  const auto prev = static_cast<std::int64_t>(previous_[i]);
  const auto prev2 = static_cast<std::int64_t>(previous2_[i]);
  switch (p) {
    case Predictor::Previous:
      return static_cast<std::int32_t>(prev);
    case Predictor::StraightLine:
      return static_cast<std::int32_t>(2 * prev - prev2);
    case Predictor::Average2:
      return static_cast<std::int32_t>((prev + prev2) / 2);  // truncated, as the readers do
    case Predictor::MinThrottle:
      return min_throttle_;
    case Predictor::Motor0:
      return v[motor0_];
    case Predictor::VbatRef:
      return vbat_ref_;
    case Predictor::MinMotor:
      return motor_low_;
    case Predictor::Zero:
    case Predictor::Increment:
      break;
  }
  return 0;
}

void LogWriter::encode(bool intra, const FrameValues& v) {
  residuals_.clear();
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    residuals_.push_back(
        static_cast<std::int32_t>(static_cast<std::int64_t>(v[i]) - predicted(i, intra, v)));
  }
  bytes_.clear();
  bytes_.push_back(intra ? 'I' : 'P');
  std::size_t i = 0;
  while (i < fields_.size()) {
    const Encoding e = intra ? fields_[i].i_encoding : fields_[i].p_encoding;
    const auto group = [&](std::size_t n) {
      return std::span<const std::int32_t>(residuals_).subspan(i, n);
    };
    switch (e) {
      case Encoding::SignedVb:
        writeSignedVb(bytes_, residuals_[i++]);
        break;
      case Encoding::UnsignedVb:
        writeUnsignedVb(bytes_, static_cast<std::uint32_t>(residuals_[i++]));
        break;
      case Encoding::Neg14Bit:
        writeNeg14Bit(bytes_, residuals_[i++]);
        break;
      case Encoding::Tag8_4S16:
        writeTag8_4S16(bytes_, group(4).first<4>());
        i += 4;
        break;
      case Encoding::Tag2_3S32:
        writeTag2_3S32(bytes_, group(3).first<3>());
        i += 3;
        break;
      case Encoding::Tag8_8Svb: {
        std::size_t n = 1;
        const auto enc = [&](std::size_t k) {
          return intra ? fields_[k].i_encoding : fields_[k].p_encoding;
        };
        while (n < 8 && i + n < fields_.size() && enc(i + n) == Encoding::Tag8_8Svb) ++n;
        writeTag8_8Svb(bytes_, group(n));
        i += n;
        break;
      }
      case Encoding::Null:
        ++i;
        break;
    }
  }
  out_.write(bytes_.data(), static_cast<std::streamsize>(bytes_.size()));
}

void LogWriter::writeLoop(const FrameValues& v) {
  if (finished_) throw std::logic_error("blackbox log: a loop after the end of the log");
  if (v.size() != fields_.size()) throw std::logic_error("blackbox log: a frame of the wrong size");
  const auto iteration = static_cast<std::uint32_t>(v[0]);
  if (iteration % static_cast<std::uint32_t>(p_interval_) != 0) return;
  const bool intra = frames_ == 0 || iteration % static_cast<std::uint32_t>(i_interval_) == 0;
  if (intra) {
    previous_ = v;  // an I-frame is both previous frames for the P-frames after it
    previous2_ = v;
    encode(true, v);
  } else {
    encode(false, v);
    previous2_.swap(previous_);
    previous_ = v;
  }
  ++frames_;
}

void LogWriter::finish() {
  if (finished_) return;
  finished_ = true;
  out_.put('E');
  out_.put(static_cast<char>(kLogEndEvent));
  out_.write(kEndOfLog, sizeof kEndOfLog);
  out_.flush();
}

}  // namespace hil::blackbox
