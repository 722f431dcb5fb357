// The standard stick programme of `fc-response`: for each axis in turn, steps of two sizes in
// both directions and a logarithmic chirp, each asked of the FC as a setpoint (degrees of tilt in
// angle mode, deg/s of roll and pitch rate in acro, deg/s of yaw rate; the throttle as a share of
// the stick's range, its steps relative to the hover's throttle where they begin). A step is the
// first half of a doublet (the setpoint held, then as long the other way, so that the quad ends
// nearly at rest), after which the baseline pilot brings it back over its start; the chirp is added
// to the baseline's own setpoint, which keeps the hover while it plays.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace host {

enum class ResponseAxis { Roll, Pitch, Yaw, Throttle };
inline constexpr std::size_t kResponseAxes = 4;
const char* responseAxisName(ResponseAxis a);
/// "roll", "pitch", "yaw" or "throttle"; nullopt for anything else.
std::optional<ResponseAxis> responseAxisFromName(const std::string& name);

struct StickProgrammeSpec {
  std::vector<ResponseAxis> axes{ResponseAxis::Roll, ResponseAxis::Pitch, ResponseAxis::Yaw};
  double settle_s = 2;         // the baseline's hover before the first part
  double step_hold_s = 1.0;    // a step's setpoint held this long, then as long the other way
  double step_centre_s = 0.5;  // then the axis centred (setpoint 0) this long
  double recover_s = 3;        // then the baseline's again
  double step_lead_s = 0.1;    // before a step, the axis's stick held still this long
  std::vector<double> angle_steps_deg{4, 8};
  // acro: roll and pitch steps are rates, held briefly (a rate held tilts the quad on and on:
  // 40 deg/s for 0.25 s is 10 degrees), and the chirp is a rate
  bool acro = false;
  std::vector<double> acro_steps_dps{20, 40};
  double acro_hold_s = 0.25;
  double chirp_acro_dps = 20;
  // a large quad's yaw authority is small: larger yaw steps saturate its motors
  std::vector<double> yaw_steps_dps{15, 30};
  // throttle: the FC's path from stick to motors is fast, and a long hold would climb or sink
  // the quad far; shares of the stick's range above or below the hover's throttle
  std::vector<double> throttle_steps{0.02, 0.04};
  double throttle_hold_s = 0.3;
  // beyond the reported bands (0.3 to 20 Hz) on both sides, so that none sits at an end
  double chirp_s = 40, chirp_from_hz = 0.2, chirp_to_hz = 25;
  // the chirp's peak: degrees of tilt, deg/s of yaw, a share of the throttle stick's range
  double chirp_angle_deg = 6, chirp_yaw_dps = 10, chirp_throttle = 0.03;
  // each axis's steps and chirp played this many times, one after the other: a real-time FC's
  // run-to-run spread averages out of the figures
  int repeats = 1;
};

struct ProgrammePart {
  enum class Kind { Step, Chirp };
  ResponseAxis axis = ResponseAxis::Roll;
  Kind kind = Kind::Step;
  double start_s = 0;    // the setpoint applies from here
  double end_s = 0;      // to here (a step: its first hold; the reverse, as long, and the
                         // centring follow)
  double amplitude = 0;  // a step's setpoint; a chirp's peak
};

class StickProgramme {
 public:
  explicit StickProgramme(const StickProgrammeSpec& spec);
  const StickProgrammeSpec& spec() const { return spec_; }
  const std::vector<ProgrammePart>& parts() const { return parts_; }
  double duration_s() const { return duration_s_; }
  /// The setpoint a step holds on `axis` at `time_s`; nullopt while the baseline flies it.
  std::optional<double> heldSetpoint(ResponseAxis axis, double time_s) const;
  /// What a chirp adds to the baseline's setpoint on `axis` at `time_s` (0 outside one).
  double addedSetpoint(ResponseAxis axis, double time_s) const;
  /// Whether `time_s` is in the lead before one of `axis`'s steps, where its stick rests.
  bool inStepLead(ResponseAxis axis, double time_s) const;

 private:
  StickProgrammeSpec spec_;
  std::vector<ProgrammePart> parts_;
  double duration_s_ = 0;
};

}  // namespace host
