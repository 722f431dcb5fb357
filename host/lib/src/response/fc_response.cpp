#include "neatpilot/host/response/fc_response.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "neatpilot/hil/fc/flight_math.hpp"

namespace host {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::size_t indexOf(ResponseAxis a) {
  return static_cast<std::size_t>(a);
}

bool acro(const hil::VirtualFcConfig& fc) {
  return fc.mode == hil::FlightMode::Acro;
}

// the first sample at or after `time_s`
std::size_t firstAt(std::span<const ResponseSample> s, double time_s) {
  const auto it = std::lower_bound(s.begin(), s.end(), time_s - 1e-9,
                                   [](const ResponseSample& r, double t) { return r.time_s < t; });
  return static_cast<std::size_t>(it - s.begin());
}

// one step's record: the samples from the first that asks for the step to the hold's end, and
// the output's mean over the 20 samples before it
struct StepWindow {
  std::size_t begin = 0, end = 0;
  double before = 0;
};

StepWindow stepWindow(const ProgrammePart& p, std::span<const ResponseSample> s) {
  const auto a = indexOf(p.axis);
  const double tolerance = 1e-3 * std::abs(p.amplitude) + 1e-9;
  // the step begins where the sticks first ask for it (the pilot's next tick); the throttle's
  // setpoint is the hover's plus the step, so its step is found by what the pilot held
  const bool relative = p.axis == ResponseAxis::Throttle;
  const auto asked = [&](const ResponseSample& r) { return relative ? r.held[a] : r.setpoint[a]; };
  std::size_t k0 = firstAt(s, p.start_s - 0.5);
  const std::size_t end = firstAt(s, p.end_s);
  while (k0 < end && !(std::abs(asked(s[k0]) - p.amplitude) <= tolerance)) ++k0;
  const std::size_t lead = std::min<std::size_t>(k0, 20);
  if (end <= k0 + 10 || lead == 0) {
    throw std::runtime_error(std::string("the ") + responseAxisName(p.axis) + " step at " +
                             std::to_string(p.start_s) + " s is not in the record");
  }
  double before = 0;
  for (std::size_t k = k0 - lead; k < k0; ++k) before += s[k].measured[a];
  return {k0, end, before / static_cast<double>(lead)};
}

StepMetrics measureStep(const StepWindow& w, std::size_t axis, std::span<const ResponseSample> s,
                        double dt_s) {
  std::vector<double> out;
  out.reserve(w.end - w.begin);
  for (std::size_t k = w.begin; k < w.end; ++k) out.push_back(s[k].measured[axis]);
  return stepMetrics(out, w.before, dt_s);
}

// the steps' mean response, each as a share of its setpoint, over the shortest hold
std::vector<double> meanStepTrace(std::span<const StepWindow> windows,
                                  std::span<const double> sizes, std::size_t axis,
                                  std::span<const ResponseSample> s) {
  if (windows.empty()) return {};
  std::size_t length = windows.front().end - windows.front().begin;
  for (const auto& w : windows) length = std::min(length, w.end - w.begin);
  std::vector<double> trace(length, 0.0);
  for (std::size_t i = 0; i < windows.size(); ++i) {
    for (std::size_t k = 0; k < length; ++k) {
      trace[k] += (s[windows[i].begin + k].measured[axis] - windows[i].before) / sizes[i];
    }
  }
  for (auto& v : trace) v /= static_cast<double>(windows.size());
  return trace;
}

nlohmann::json stepJson(const StepMetrics& m) {
  return {{"delay_ms", m.delay_ms},
          {"rise_ms", m.rise_ms},
          {"overshoot_pct", m.overshoot_pct},
          {"settle_ms", m.settle_ms}};
}

}  // namespace

double setpointOfStick(const hil::VirtualFcConfig& fc, ResponseAxis axis, double stick_us) {
  switch (axis) {
    case ResponseAxis::Throttle:
      return (stick_us - 1000.0) / 1000.0;
    case ResponseAxis::Yaw:
      return hil::acroRateDps(fc, indexOf(axis), hil::stickDeflection(stick_us));
    default:
      return acro(fc) ? hil::acroRateDps(fc, indexOf(axis), hil::stickDeflection(stick_us))
                      : hil::angleTargetDeg(fc, indexOf(axis), hil::stickDeflection(stick_us));
  }
}

double stickForSetpoint(const hil::VirtualFcConfig& fc, ResponseAxis axis, double setpoint) {
  switch (axis) {
    case ResponseAxis::Throttle:
      return std::clamp(1000.0 + 1000.0 * setpoint, 1000.0, 2000.0);
    case ResponseAxis::Yaw:
      return 1500.0 + 500.0 * hil::deflectionForAcroRate(fc, indexOf(axis), setpoint);
    default:
      return 1500.0 + 500.0 * (acro(fc) ? hil::deflectionForAcroRate(fc, indexOf(axis), setpoint)
                                        : hil::deflectionForAngle(fc, indexOf(axis), setpoint));
  }
}

ProgrammePilot::ProgrammePilot(const StickProgramme& programme, const hil::VirtualFcConfig& fc,
                               const sim::AirframeModel& model)
    : programme_(programme), fc_(fc), baseline_(fc, model) {}

hil::Sticks ProgrammePilot::act(const hil::PilotInput& in) {
  hil::Sticks s = baseline_.act(in);
  held_.fill(std::numeric_limits<double>::quiet_NaN());
  for (const auto axis : programme_.spec().axes) {
    const auto a = indexOf(axis);
    double& stick = axis == ResponseAxis::Roll    ? s.roll_us
                    : axis == ResponseAxis::Pitch ? s.pitch_us
                    : axis == ResponseAxis::Yaw   ? s.yaw_us
                                                  : s.throttle_us;
    const double added = programme_.addedSetpoint(axis, in.time_s);
    added_[a] = added;
    const auto held = programme_.heldSetpoint(axis, in.time_s);
    if (axis == ResponseAxis::Throttle) {
      // a step holds the hover's throttle where it began, plus the step
      if (held) {
        stick = stickForSetpoint(fc_, axis, setpointOfStick(fc_, axis, throttle_base_us_) + *held);
      } else {
        throttle_base_us_ = stick;
        if (added != 0)
          stick = stickForSetpoint(fc_, axis, setpointOfStick(fc_, axis, stick) + added);
      }
    } else if (programme_.inStepLead(axis, in.time_s)) {
      if (!resting_[a]) resting_us_[a] = stick;
      stick = resting_us_[a];
    } else if (held) {
      stick = stickForSetpoint(fc_, axis, *held);
    } else if (added != 0) {
      stick = stickForSetpoint(fc_, axis, setpointOfStick(fc_, axis, stick) + added);
    }
    resting_[a] = programme_.inStepLead(axis, in.time_s);
    if (held) held_[a] = *held;
  }
  return s;
}

ResponseRecorder::ResponseRecorder(const hil::VirtualFcConfig& fc, const ProgrammePilot& pilot,
                                   std::size_t expected_rows)
    : fc_(fc), pilot_(pilot) {
  samples_.reserve(expected_rows);
}

void ResponseRecorder::record(const hil::TelemetryRow& row) {
  ResponseSample s;
  s.time_s = row.time_s;
  s.setpoint = {setpointOfStick(fc_, ResponseAxis::Roll, row.sticks.roll_us),
                setpointOfStick(fc_, ResponseAxis::Pitch, row.sticks.pitch_us),
                setpointOfStick(fc_, ResponseAxis::Yaw, row.sticks.yaw_us),
                setpointOfStick(fc_, ResponseAxis::Throttle, row.sticks.throttle_us)};
  s.added = pilot_.added();
  s.held = pilot_.held();
  const auto wanted = acro(fc_) ? hil::FcMode::Acro : hil::FcMode::Angle;
  if (row.armed && row.mode == wanted) ++wanted_rows_;
  if (row.armed && (row.mode == hil::FcMode::Acro || row.mode == hil::FcMode::Angle) &&
      row.mode != wanted) {
    other_mode_ = row.mode;
    ++other_rows_;
  }
  double motors = 0;
  for (const double m : row.motors) motors += m;
  // a right yaw stick turns the nose clockwise seen from above: about -z in FLU; in acro the
  // roll and pitch rates, right side down and nose down positive as the tilts: about +x, +y
  const bool rates = acro(fc_);
  s.measured = {rates ? row.rates_radps.x() * kRadToDeg : row.roll_deg,
                rates ? row.rates_radps.y() * kRadToDeg : row.pitch_deg,
                -row.rates_radps.z() * kRadToDeg, motors / static_cast<double>(row.motors.size())};
  samples_.push_back(s);
}

namespace {

// one play of a chirp: what the sticks asked, what the quad did, what the chirp added
struct ChirpSignals {
  std::vector<double> setpoint, measured, added;
};

ChirpSignals chirpSignals(const ProgrammePart& p, std::span<const ResponseSample> samples,
                          double dt_s, std::size_t a) {
  const std::size_t begin = firstAt(samples, p.start_s), end = firstAt(samples, p.end_s);
  if (end <= begin || end - begin < static_cast<std::size_t>(0.9 * (p.end_s - p.start_s) / dt_s)) {
    throw std::runtime_error(std::string("the ") + responseAxisName(p.axis) +
                             " chirp is not in the record");
  }
  ChirpSignals c;
  c.setpoint.reserve(end - begin);
  c.measured.reserve(end - begin);
  c.added.reserve(end - begin);
  for (std::size_t k = begin; k < end; ++k) {
    c.setpoint.push_back(samples[k].setpoint[a]);
    c.measured.push_back(samples[k].measured[a]);
    c.added.push_back(samples[k].added[a]);
  }
  return c;
}

}  // namespace

std::vector<AxisResponse> analyseResponse(const StickProgramme& programme,
                                          std::span<const ResponseSample> samples,
                                          const SpectralOptions& options) {
  if (samples.size() < 2) throw std::runtime_error("the flight recorded nothing");
  const double dt_s = samples[1].time_s - samples[0].time_s;
  std::vector<AxisResponse> out;
  for (const auto axis : programme.spec().axes) {
    AxisResponse r;
    r.axis = axis;
    r.dt_s = dt_s;
    const auto a = indexOf(axis);
    std::vector<StepWindow> windows;
    std::vector<ChirpSignals> chirps;  // one per play of the axis's chirp
    for (const auto& p : programme.parts()) {
      if (p.axis != axis) continue;
      if (p.kind == ProgrammePart::Kind::Step) {
        windows.push_back(stepWindow(p, samples));
        r.step_sizes.push_back(p.amplitude);
        r.steps.push_back(measureStep(windows.back(), a, samples, dt_s));
        continue;
      }
      chirps.push_back(chirpSignals(p, samples, dt_s, a));
    }
    // the baseline flies on under the chirp: the chirp is the excitation
    std::vector<SpectralRecord> records;
    for (const auto& c : chirps) records.push_back({c.setpoint, c.measured, c.added});
    if (!records.empty()) r.frequency_response = frequencyResponse(records, dt_s, options);
    r.step = meanStepMetrics(r.steps);
    r.step_trace = meanStepTrace(windows, r.step_sizes, a, samples);
    out.push_back(std::move(r));
  }
  return out;
}

nlohmann::json responseJson(const std::string& fc, const std::string& mode,
                            std::span<const AxisResponse> axes) {
  nlohmann::json j{{"fc", fc}, {"mode", mode}, {"axes", nlohmann::json::object()}};
  for (const auto& a : axes) {
    nlohmann::json steps = nlohmann::json::array();
    for (std::size_t i = 0; i < a.steps.size(); ++i) {
      auto s = stepJson(a.steps[i]);
      s["setpoint"] = a.step_sizes[i];
      steps.push_back(s);
    }
    nlohmann::json bands = nlohmann::json::array();
    for (const auto& p : a.frequency_response) {
      bands.push_back({{"hz", p.hz},
                       {"gain_db", p.gain_db},
                       {"phase_deg", p.phase_deg},
                       {"coherence", p.coherence}});
    }
    j["axes"][responseAxisName(a.axis)] = {
        {"unit", a.axis == ResponseAxis::Throttle                ? "share"
                 : a.axis == ResponseAxis::Yaw || mode == "acro" ? "deg/s"
                                                                 : "deg"},
        {"step", stepJson(a.step)},
        {"steps", steps},
        {"step_response", {{"dt_ms", a.dt_s * 1000}, {"normalised", a.step_trace}}},
        {"frequency_response", bands}};
  }
  return j;
}

}  // namespace host
