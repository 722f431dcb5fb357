// An evolved network as a pilot. Inputs: the six IMU axes (specific force, then body rates,
// FLU), each times its scale so that a hovering quad reads inside the steepened sigmoid's
// near-linear range, then the optional extra inputs. Outputs 0..3: throttle, yaw, pitch, roll,
// each mapped from [0, 1] to [rc_min_us, rc_max_us].
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "neatpilot/hil/pilots/pilot.hpp"
#include "neatpilot/hil/pilots/pilot_inputs.hpp"
#include "neatpilot/host/config/config.hpp"
#include "neatpilot/neat/network.hpp"

namespace host {

// The extra inputs are hil's (pilot_inputs.hpp): one definition for host, recorder and FC.
using hil::ExtraInput;
using hil::extraInputFromName;
using hil::extraInputName;
using hil::kTargetIntegralLimit;

/// pilot.extra_inputs: a comma list of input names, each at most once; ConfigError otherwise.
std::vector<ExtraInput> parseExtraInputs(std::string_view list);

struct PilotIo {
  double acc_scale = 0.05;  // per m/s^2
  double gyro_scale = 0.2;  // per rad/s
  double rc_min_us = 1000, rc_max_us = 2000;
  // the yaw stick stays centred and the FC holds the heading; the network's yaw output is unused
  bool yaw_centred = false;
  std::vector<ExtraInput> extras;
  neat::NetworkOptions network;  // the bias input's value and how values propagate
  int inputCount() const;
  /// Names of the network's inputs in order ("acc_x", ..., "target_body_x", ...).
  std::vector<std::string> inputNames() const;
};

inline constexpr int kPilotOutputs = 4;
inline constexpr int kMaxPilotInputs = 16;

PilotIo pilotIoFrom(const Config& c);
/// What makes `io` unflyable (sticks outside 900..2100 us or reversed, scales not positive and
/// finite), or empty: one check for settings and for pilot files, so that fly, evaluate and
/// export refuse the same values.
std::string pilotIoProblem(const PilotIo& io);

class GenomePilot final : public hil::Pilot {
 public:
  GenomePilot(const neat::Genome& genome, const PilotIo& io);
  void reset() override;
  hil::Sticks act(const hil::PilotInput& in) override;
  const neat::Network& network() const { return net_; }

 private:
  neat::Network net_;
  PilotIo io_;
  std::array<double, kMaxPilotInputs> inputs_{};
  sim::Vec3 target_integral_{0, 0, 0};
  double last_time_s_ = -1;  // below 0 until the first step of a flight
};

}  // namespace host
