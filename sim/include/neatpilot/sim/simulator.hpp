// One simulated quad on its own ODE world. Stages per step: wind -> rotors -> forces -> contact
// -> integrate (ODE) -> truth mirror -> events -> IMU. Safe to run one per thread.
#pragma once

#include <cstdint>
#include <memory>

#include "neatpilot/sim/airframe/airframe.hpp"
#include "neatpilot/sim/sensors/imu_model.hpp"
#include "neatpilot/sim/sim_state.hpp"
#include "neatpilot/sim/wind.hpp"

namespace sim {

struct BoundsSpec {
  Vec3 min_m{-10, -10, -1};
  Vec3 max_m{10, 10, 10};
};

/// Read-only surroundings shared by every episode of a run.
struct EnvironmentSpec {
  ImuSpec imu;
  WindSpec wind;
  BoundsSpec bounds;
  double ground_friction = 0.8;
  bool ground = true;
};

struct InitialPose {
  Vec3 position_m{0, 0, 0};
  Quat attitude = Quat::Identity();
  Vec3 velocity_mps{0, 0, 0};
  Vec3 angular_velocity_radps{0, 0, 0};                 // body
  std::array<double, kMotorCount> rotor_speed_radps{};  // e.g. hover speed for an airborne start
};

/// A pose hovering at `position` with the rotors already at hover speed.
InitialPose hoverPose(const AirframeModel& model, const Vec3& position);

class OdeWorld;

class Simulator {
 public:
  /// The model and environment must outlive the simulator (they are shared, not copied).
  Simulator(const AirframeModel& model, const EnvironmentSpec& env);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Starts an episode: pose, rotors stopped, biases and gusts drawn from `seed`.
  void reset(const InitialPose& pose, std::uint64_t seed);
  /// Advances one dt with the given normalised motor commands. Never allocates or throws.
  void step(const MotorCommand& command);

  const SimState& state() const { return state_; }
  const AirframeModel& model() const { return model_; }
  const EnvironmentSpec& environment() const { return env_; }

 private:
  const AirframeModel& model_;
  const EnvironmentSpec& env_;
  std::unique_ptr<OdeWorld> world_;
  SimState state_;
  int imu_decimation_ = 1;
};

}  // namespace sim
