#include "neatpilot/host/episode/genome_pilot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace host {

int PilotIo::inputCount() const {
  int n = 6;
  for (const auto e : extras) n += hil::extraInputValues(e);
  return n;
}

std::vector<std::string> PilotIo::inputNames() const {
  std::vector<std::string> names{"acc_x", "acc_y", "acc_z", "gyro_x", "gyro_y", "gyro_z"};
  for (const auto e : extras) {
    const std::string base = extraInputName(e);
    if (hil::extraInputValues(e) == 1) {
      names.push_back(base);
    } else {
      for (const char* axis : {"_x", "_y", "_z"}) names.push_back(base + axis);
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
  // a step longer than 0.1 s is a pause in the stream, not time flown
  const double dt = last_time_s_ < 0 ? 0.0 : std::clamp(in.time_s - last_time_s_, 0.0, 0.1);
  last_time_s_ = in.time_s;
  k += hil::assembleExtras(io_.extras, {s.attitude, s.position_m, s.velocity_mps, in.target_m}, dt,
                           target_integral_, &inputs_[k]);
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
