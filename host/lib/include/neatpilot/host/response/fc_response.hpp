// `fc-response`: the stick programme flown on any backend and the FC's answer measured. The
// programme's setpoints become sticks through the tune the pilots train on (the virtual FC's
// rate curves and angle limit), and the recorded sticks become setpoints again, so that every
// backend is measured against the same input.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "neatpilot/hil/fc/fc_config.hpp"
#include "neatpilot/hil/pilots/baseline_pilot.hpp"
#include "neatpilot/hil/session/session.hpp"
#include "neatpilot/host/response/response_analysis.hpp"
#include "neatpilot/host/response/stick_programme.hpp"

namespace host {

/// The setpoint a stick asks for under `fc`'s tune: angle mode's tilt in degrees for roll and
/// pitch (in acro, fc.mode, their rates in deg/s), the yaw rate in deg/s, the throttle as a
/// share of the stick's range (0 .. 1).
double setpointOfStick(const hil::VirtualFcConfig& fc, ResponseAxis axis, double stick_us);
/// The stick that asks for `setpoint` (clamped to full stick).
double stickForSetpoint(const hil::VirtualFcConfig& fc, ResponseAxis axis, double setpoint);

/// Flies the programme's parts over the baseline pilot, which holds the hover between them.
class ProgrammePilot final : public hil::Pilot {
 public:
  ProgrammePilot(const StickProgramme& programme, const hil::VirtualFcConfig& fc,
                 const sim::AirframeModel& model);
  void reset() override { baseline_.reset(); }
  hil::Sticks act(const hil::PilotInput& in) override;
  /// What a chirp added to each axis's setpoint (roll, pitch, yaw, throttle) in the sticks last
  /// sent.
  const std::array<double, kResponseAxes>& added() const { return added_; }
  /// The step each axis held in the sticks last sent (NaN where none): the throttle's is
  /// relative to the hover's throttle where the step began.
  const std::array<double, kResponseAxes>& held() const { return held_; }

 private:
  const StickProgramme& programme_;
  hil::VirtualFcConfig fc_;
  hil::BaselinePilot baseline_;
  std::array<double, kResponseAxes> added_{};
  std::array<double, kResponseAxes> held_{};
  double throttle_base_us_ = 0;  // the hover's throttle where the current throttle step began
  std::array<double, kResponseAxes> resting_us_{};  // each axis's stick through a step's lead
  std::array<bool, kResponseAxes> resting_{};
};

/// One recorded instant: per axis (roll, pitch, yaw, throttle) the setpoint of the stick sent,
/// the part of it a chirp added, the step held (NaN where none), and what the quad and FC did
/// (tilt in degrees; yaw rate in deg/s, clockwise seen from above positive, as the stick's; the
/// motors' mean command, 0 .. 1, for the throttle).
struct ResponseSample {
  double time_s = 0;
  std::array<double, kResponseAxes> setpoint{};
  std::array<double, kResponseAxes> added{};
  std::array<double, kResponseAxes> held{};
  std::array<double, kResponseAxes> measured{};
};

/// Keeps every telemetry row as a ResponseSample (reserved up front: no allocation in flight).
class ResponseRecorder final : public hil::TelemetrySink {
 public:
  ResponseRecorder(const hil::VirtualFcConfig& fc, const ProgrammePilot& pilot,
                   std::size_t expected_rows);
  void record(const hil::TelemetryRow& row) override;
  std::span<const ResponseSample> samples() const { return samples_; }
  /// The mode (angle or acro) the FC reported in most of its armed rows when that is not the
  /// programme's; Unknown otherwise. A backend that polls the mode may report the one before
  /// for a row or two, so a few rows do not count.
  hil::FcMode otherMode() const {
    return other_rows_ > wanted_rows_ ? other_mode_ : hil::FcMode::Unknown;
  }

 private:
  hil::VirtualFcConfig fc_;
  hil::FcMode other_mode_ = hil::FcMode::Unknown;
  std::size_t wanted_rows_ = 0, other_rows_ = 0;
  const ProgrammePilot& pilot_;
  std::vector<ResponseSample> samples_;
};

struct AxisResponse {
  ResponseAxis axis = ResponseAxis::Roll;
  std::vector<double> step_sizes;  // each step's setpoint
  std::vector<StepMetrics> steps;
  StepMetrics step;  // their mean
  // the steps' mean response as a share of each one's setpoint, a sample every dt_s from the
  // step on, over the shortest hold: what report overlays
  std::vector<double> step_trace;
  double dt_s = 0;
  std::vector<FrequencyPoint> frequency_response;
};

/// Each programmed axis's steps and chirp, from the recorded samples (uniformly spaced).
/// Throws std::runtime_error when a part is missing from the record (the flight ended early).
std::vector<AxisResponse> analyseResponse(const StickProgramme& programme,
                                          std::span<const ResponseSample> samples,
                                          const SpectralOptions& options = {});

/// {"fc": ..., "mode": ..., "axes": {"roll": {"step": {...}, "steps": [...],
/// "step_response": {"dt_ms": ..., "normalised": [...]}, "frequency_response": [...]}, ...}}
nlohmann::json responseJson(const std::string& fc, const std::string& mode,
                            std::span<const AxisResponse> axes);

}  // namespace host
