// What a pilot network reads after the six IMU axes, defined once: the input kinds, their names,
// sizes and units, and one assembly each for the host (SI, from ground truth standing in for a
// GPS or baro estimate) and for a network compiled into the FC (firmware units, from the GPS
// fix and the FC's own attitude). GenomePilot, export's flight recorder and the virtual FC's
// on-board pilot all use these.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "neatpilot/sim/frames.hpp"

namespace hil {

/// target_body and velocity_body turn with the quad, so a network that reads them flies the same
/// whatever its heading. target_integral_body is target_body integrated over the flight (m s,
/// each axis clamped to +-kTargetIntegralLimit): the memory a pilot needs to trim out the steady
/// tilt an IMU bias leaves in the FC's level. The exported C integrates it beside the network
/// too, so a pilot that reads it flies the same on board.
enum class ExtraInput : std::uint8_t {
  TargetBody,
  Velocity,
  Altitude,
  VelocityBody,
  TargetIntegralBody
};

inline constexpr double kTargetIntegralLimit = 1.0;  // m s
inline constexpr ExtraInput kExtraInputs[] = {ExtraInput::TargetBody, ExtraInput::Velocity,
                                              ExtraInput::Altitude, ExtraInput::VelocityBody,
                                              ExtraInput::TargetIntegralBody};

/// "target_body", "velocity", "altitude", "velocity_body", "target_integral_body": the names in
/// pilot.extra_inputs and pilot files; the network's inputs are these with _x, _y, _z.
const char* extraInputName(ExtraInput e);
std::optional<ExtraInput> extraInputFromName(std::string_view name);
/// 1 for the altitude, 3 for the vectors.
int extraInputValues(ExtraInput e);
/// "cm", "cm/s" or "mm s" (the integral): the unit of the input in firmware.
const char* extraInputFirmwareUnit(ExtraInput e);
/// The SI value of one firmware unit (0.01 or 0.001).
double extraInputSiPerFirmwareUnit(ExtraInput e);

/// Where the quad is and where it should go, world ENU, as the pilot knows it.
struct PilotObservation {
  const sim::Quat& attitude;  // body to world
  const sim::Vec3& position_m;
  const sim::Vec3& velocity_mps;
  const sim::Vec3& target_m;
};

/// The extras' values in SI (m, m/s), in order, into `out`; returns how many. `integral` is the
/// caller's target_integral_body state, advanced by `dt_s`.
std::size_t assembleExtras(std::span<const ExtraInput> extras, const PilotObservation& o,
                           double dt_s, sim::Vec3& integral, double* out);
/// The same in firmware units (cm, cm/s, mm s, saturated to int16), as the firmware glue
/// computes them on board.
std::size_t assembleFirmwareExtras(std::span<const ExtraInput> extras, const PilotObservation& o,
                                   double dt_s, sim::Vec3& integral, std::int16_t* out);

}  // namespace hil
