#include "neatpilot/hil/pilots/pilot_inputs.hpp"

#include <algorithm>

#include "neatpilot/hil/backends/inav_units.hpp"

namespace hil {
namespace {

std::int16_t centi(double v) {
  return saturateI16(v * 100.0);
}

}  // namespace

const char* extraInputName(ExtraInput e) {
  switch (e) {
    case ExtraInput::TargetBody:
      return "target_body";
    case ExtraInput::Velocity:
      return "velocity";
    case ExtraInput::Altitude:
      return "altitude";
    case ExtraInput::VelocityBody:
      return "velocity_body";
    case ExtraInput::TargetIntegralBody:
      return "target_integral_body";
  }
  return "?";
}

std::optional<ExtraInput> extraInputFromName(std::string_view name) {
  for (const auto e : kExtraInputs) {
    if (name == extraInputName(e)) return e;
  }
  return std::nullopt;
}

int extraInputValues(ExtraInput e) {
  return e == ExtraInput::Altitude ? 1 : 3;
}

const char* extraInputFirmwareUnit(ExtraInput e) {
  if (e == ExtraInput::TargetIntegralBody) return "mm s";
  return e == ExtraInput::Velocity || e == ExtraInput::VelocityBody ? "cm/s" : "cm";
}

double extraInputSiPerFirmwareUnit(ExtraInput e) {
  return e == ExtraInput::TargetIntegralBody ? 0.001 : 0.01;
}

std::size_t assembleExtras(std::span<const ExtraInput> extras, const PilotObservation& o,
                           double dt_s, sim::Vec3& integral, double* out) {
  const sim::Vec3 target_body = o.attitude.conjugate() * (o.target_m - o.position_m);
  std::size_t k = 0;
  for (const auto e : extras) {
    switch (e) {
      case ExtraInput::TargetBody:
        for (int a = 0; a < 3; ++a) out[k++] = target_body[a];
        break;
      case ExtraInput::TargetIntegralBody:
        for (int a = 0; a < 3; ++a) {
          integral[a] = std::clamp(integral[a] + target_body[a] * dt_s, -kTargetIntegralLimit,
                                   kTargetIntegralLimit);
          out[k++] = integral[a];
        }
        break;
      case ExtraInput::Velocity:
        for (int a = 0; a < 3; ++a) out[k++] = o.velocity_mps[a];
        break;
      case ExtraInput::Altitude:
        out[k++] = o.position_m.z();
        break;
      case ExtraInput::VelocityBody: {
        const sim::Vec3 body = o.attitude.conjugate() * o.velocity_mps;
        for (int a = 0; a < 3; ++a) out[k++] = body[a];
        break;
      }
    }
  }
  return k;
}

std::size_t assembleFirmwareExtras(std::span<const ExtraInput> extras, const PilotObservation& o,
                                   double dt_s, sim::Vec3& integral, std::int16_t* out) {
  std::size_t k = 0;
  for (const auto e : extras) {
    switch (e) {
      case ExtraInput::TargetBody: {
        const sim::Vec3 body = o.attitude.conjugate() * (o.target_m - o.position_m);
        for (int a = 0; a < 3; ++a) out[k++] = centi(body[a]);
        break;
      }
      case ExtraInput::TargetIntegralBody: {
        const sim::Vec3 body = o.attitude.conjugate() * (o.target_m - o.position_m);
        for (int a = 0; a < 3; ++a) {
          integral[a] =
              std::clamp(integral[a] + body[a] * dt_s, -kTargetIntegralLimit, kTargetIntegralLimit);
          out[k++] = saturateI16(integral[a] * 1000.0);
        }
        break;
      }
      case ExtraInput::Velocity:
        for (int a = 0; a < 3; ++a) out[k++] = centi(o.velocity_mps[a]);
        break;
      case ExtraInput::Altitude:
        out[k++] = centi(o.position_m.z());
        break;
      case ExtraInput::VelocityBody: {
        const sim::Vec3 body = o.attitude.conjugate() * o.velocity_mps;
        for (int a = 0; a < 3; ++a) out[k++] = centi(body[a]);
        break;
      }
    }
  }
  return k;
}

}  // namespace hil
