#include "neatpilot/host/genome_pilot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace host {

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
  for (const auto e : {ExtraInput::TargetBody, ExtraInput::Velocity, ExtraInput::Altitude,
                       ExtraInput::VelocityBody, ExtraInput::TargetIntegralBody}) {
    if (name == extraInputName(e)) return e;
  }
  return std::nullopt;
}

int PilotIo::inputCount() const {
  int n = 6;
  for (const auto e : extras) n += e == ExtraInput::Altitude ? 1 : 3;
  return n;
}

std::vector<std::string> PilotIo::inputNames() const {
  std::vector<std::string> names{"acc_x", "acc_y", "acc_z", "gyro_x", "gyro_y", "gyro_z"};
  for (const auto e : extras) {
    switch (e) {
      case ExtraInput::TargetBody:
        names.insert(names.end(), {"target_body_x", "target_body_y", "target_body_z"});
        break;
      case ExtraInput::Velocity:
        names.insert(names.end(), {"velocity_x", "velocity_y", "velocity_z"});
        break;
      case ExtraInput::Altitude:
        names.push_back("altitude");
        break;
      case ExtraInput::VelocityBody:
        names.insert(names.end(), {"velocity_body_x", "velocity_body_y", "velocity_body_z"});
        break;
      case ExtraInput::TargetIntegralBody:
        names.insert(names.end(), {"target_integral_body_x", "target_integral_body_y",
                                   "target_integral_body_z"});
        break;
    }
  }
  return names;
}

PilotIo pilotIoFrom(const Config& c) {
  PilotIo io;
  io.acc_scale = c.getDouble("pilot.acc_scale");
  io.gyro_scale = c.getDouble("pilot.gyro_scale");
  io.rc_min_us = c.getDouble("pilot.rc_min_us");
  io.rc_max_us = c.getDouble("pilot.rc_max_us");
  const auto& yaw = c.getString("pilot.yaw");
  if (yaw != "network" && yaw != "centred") {
    throw ConfigError("pilot.yaw: '" + yaw + "' is not network or centred");
  }
  io.yaw_centred = yaw == "centred";
  if (const auto why = pilotIoProblem(io); !why.empty()) throw ConfigError("pilot: " + why);
  io.network.bias = c.getDouble("neat.bias_input");
  // the vocabulary was checked when the setting was made
  io.network.propagation = *neat::propagationFromName(c.getString("neat.propagation"));
  try {
    io.extras = parseExtraInputs(c.getString("pilot.extra_inputs"));
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("pilot.extra_inputs: ") + e.what());
  }
  return io;
}

std::vector<ExtraInput> parseExtraInputs(std::string_view list) {
  std::vector<ExtraInput> extras;
  std::size_t pos = 0;
  while (pos < list.size()) {
    const auto comma = std::min(list.find(',', pos), list.size());
    std::string name(list.substr(pos, comma - pos));
    std::erase(name, ' ');
    pos = comma + 1;
    if (name.empty()) continue;
    const auto found = extraInputFromName(name);
    if (!found) {
      throw ConfigError("'" + name +
                        "' is not an input; use target_body, velocity, velocity_body, "
                        "target_integral_body, altitude");
    }
    if (std::find(extras.begin(), extras.end(), *found) != extras.end()) {
      throw ConfigError("names '" + name + "' twice");
    }
    extras.push_back(*found);
  }
  return extras;
}

std::string pilotIoProblem(const PilotIo& io) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0 && v <= 100; };
  if (!positive(io.acc_scale)) return "acc_scale must be above 0 and at most 100";
  if (!positive(io.gyro_scale)) return "gyro_scale must be above 0 and at most 100";
  if (!(io.rc_min_us >= 900 && io.rc_max_us <= 2100 && io.rc_min_us < io.rc_max_us)) {
    return "rc_min_us and rc_max_us must lie within 900..2100 us, rc_min_us below rc_max_us";
  }
  return {};
}

GenomePilot::GenomePilot(const neat::Genome& genome, const PilotIo& io)
    : net_(genome, io.network), io_(io) {
  if (genome.inputs != io.inputCount() || genome.outputs != kPilotOutputs) {
    throw std::invalid_argument("the genome has " + std::to_string(genome.inputs) + " inputs and " +
                                std::to_string(genome.outputs) + " outputs; this pilot needs " +
                                std::to_string(io.inputCount()) + " and " +
                                std::to_string(kPilotOutputs));
  }
}

void GenomePilot::reset() {
  net_.reset();
  target_integral_.setZero();
  last_time_s_ = -1;
}

hil::Sticks GenomePilot::act(const hil::PilotInput& in) {
  const auto& imu = *in.imu;
  std::size_t k = 0;
  for (int a = 0; a < 3; ++a) inputs_[k++] = imu.specific_force_mps2[a] * io_.acc_scale;
  for (int a = 0; a < 3; ++a) inputs_[k++] = imu.gyro_radps[a] * io_.gyro_scale;
  const auto& s = *in.truth;
  const sim::Vec3 target_body = s.attitude.conjugate() * (in.target_m - s.position_m);
  // a step longer than 0.1 s is a pause in the stream, not time flown
  const double dt = last_time_s_ < 0 ? 0.0 : std::clamp(in.time_s - last_time_s_, 0.0, 0.1);
  last_time_s_ = in.time_s;
  for (const auto e : io_.extras) {
    switch (e) {
      case ExtraInput::TargetBody:
        for (int a = 0; a < 3; ++a) inputs_[k++] = target_body[a];
        break;
      case ExtraInput::TargetIntegralBody:
        for (int a = 0; a < 3; ++a) {
          target_integral_[a] = std::clamp(target_integral_[a] + target_body[a] * dt,
                                           -kTargetIntegralLimit, kTargetIntegralLimit);
          inputs_[k++] = target_integral_[a];
        }
        break;
      case ExtraInput::Velocity:
        for (int a = 0; a < 3; ++a) inputs_[k++] = s.velocity_mps[a];
        break;
      case ExtraInput::Altitude:
        inputs_[k++] = s.position_m.z();
        break;
      case ExtraInput::VelocityBody: {
        const sim::Vec3 body = s.attitude.conjugate() * s.velocity_mps;
        for (int a = 0; a < 3; ++a) inputs_[k++] = body[a];
        break;
      }
    }
  }
  std::array<double, kPilotOutputs> out{};
  net_.activate(std::span<const double>(inputs_.data(), k), out);
  const double span = io_.rc_max_us - io_.rc_min_us;
  auto stick = [&](double v) { return io_.rc_min_us + std::clamp(v, 0.0, 1.0) * span; };
  hil::Sticks st;
  st.throttle_us = stick(out[0]);
  st.yaw_us = io_.yaw_centred ? 1500.0 : stick(out[1]);
  st.pitch_us = stick(out[2]);
  st.roll_us = stick(out[3]);
  return st;
}

}  // namespace host
