#include "neatpilot/host/response/stick_programme.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace host {

namespace {
// ResponseAxis' order
constexpr std::array<const char*, kResponseAxes> kAxisNames{"roll", "pitch", "yaw", "throttle"};
}  // namespace

const char* responseAxisName(ResponseAxis a) {
  return kAxisNames[static_cast<std::size_t>(a)];
}

std::optional<ResponseAxis> responseAxisFromName(const std::string& name) {
  for (const auto a :
       {ResponseAxis::Roll, ResponseAxis::Pitch, ResponseAxis::Yaw, ResponseAxis::Throttle}) {
    if (name == responseAxisName(a)) return a;
  }
  return std::nullopt;
}

StickProgramme::StickProgramme(const StickProgrammeSpec& spec) : spec_(spec) {
  double t = spec.settle_s;
  for (const auto axis : spec.axes) {
    const bool yaw = axis == ResponseAxis::Yaw, throttle = axis == ResponseAxis::Throttle;
    const bool rate = spec.acro && !yaw && !throttle;
    const auto& sizes = yaw        ? spec.yaw_steps_dps
                        : throttle ? spec.throttle_steps
                        : rate     ? spec.acro_steps_dps
                                   : spec.angle_steps_deg;
    const double hold = throttle ? spec.throttle_hold_s
                        : rate   ? spec.acro_hold_s
                                 : spec.step_hold_s;
    for (int play = 0; play < spec.repeats; ++play) {
      for (const double size : sizes) {
        for (const double sign : {1.0, -1.0}) {
          parts_.push_back({axis, ProgrammePart::Kind::Step, t, t + hold, sign * size});
          t += 2 * hold + spec.step_centre_s + spec.recover_s;
        }
      }
      parts_.push_back({axis, ProgrammePart::Kind::Chirp, t, t + spec.chirp_s,
                        yaw        ? spec.chirp_yaw_dps
                        : throttle ? spec.chirp_throttle
                        : rate     ? spec.chirp_acro_dps
                                   : spec.chirp_angle_deg});
      t += spec.chirp_s + spec.recover_s;
    }
  }
  duration_s_ = t;
}

std::optional<double> StickProgramme::heldSetpoint(ResponseAxis axis, double time_s) const {
  for (const auto& p : parts_) {
    if (p.axis != axis || p.kind != ProgrammePart::Kind::Step || time_s < p.start_s) continue;
    const double into = time_s - p.start_s, hold = p.end_s - p.start_s;
    if (into < hold) return p.amplitude;
    if (into < 2 * hold) return -p.amplitude;
    if (into < 2 * hold + spec_.step_centre_s) return 0.0;
  }
  return std::nullopt;
}

bool StickProgramme::inStepLead(ResponseAxis axis, double time_s) const {
  for (const auto& p : parts_) {
    if (p.axis != axis || p.kind != ProgrammePart::Kind::Step) continue;
    if (time_s >= p.start_s - spec_.step_lead_s && time_s < p.start_s) return true;
  }
  return false;
}

double StickProgramme::addedSetpoint(ResponseAxis axis, double time_s) const {
  for (const auto& p : parts_) {
    if (p.axis != axis || p.kind != ProgrammePart::Kind::Chirp) continue;
    if (time_s < p.start_s || time_s >= p.end_s) continue;
    // frequency f0 * k^(t / T), k = f1 / f0: the phase is its integral
    const double tau = time_s - p.start_s;
    const double k = spec_.chirp_to_hz / spec_.chirp_from_hz;
    const double phase = 2 * std::numbers::pi * spec_.chirp_from_hz * spec_.chirp_s / std::log(k) *
                         (std::pow(k, tau / spec_.chirp_s) - 1);
    return p.amplitude * std::sin(phase);
  }
  return 0;
}

}  // namespace host
