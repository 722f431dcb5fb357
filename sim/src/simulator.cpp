#include "neatpilot/sim/simulator.hpp"

#include <cmath>
#include <stdexcept>

#include "neatpilot/sim/airframe/rotors.hpp"
#include "neatpilot/sim/rng.hpp"
#include "ode_world.hpp"

namespace sim {
namespace {

// far beyond any airframe: a wrench this large means the inputs have diverged
constexpr double kMaxWrench = 1e7;

bool finite(const Vec3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

Vec3 toVec3(const dReal* p) {
  return Vec3(p[0], p[1], p[2]);
}

bool inside(const BoundsSpec& b, const Vec3& p) {
  return (p.array() >= b.min_m.array()).all() && (p.array() <= b.max_m.array()).all();
}

double packVoltage(const BatterySpec& b, const BatteryState& s) {
  const double cell = b.empty_cell_v + (b.full_cell_v - b.empty_cell_v) * s.state_of_charge;
  return b.cells * cell - s.current_a * b.internal_resistance_ohm;
}

}  // namespace

InitialPose hoverPose(const AirframeModel& model, const Vec3& position) {
  InitialPose p;
  p.position_m = position;
  p.rotor_speed_radps.fill(model.hover_rotor_speed_radps);
  return p;
}

Simulator::Simulator(const AirframeModel& model, const EnvironmentSpec& env)
    : model_(model), env_(env), world_(std::make_unique<OdeWorld>(model, env.ground_friction)) {
  const double ratio = 1.0 / (env.imu.rate_hz * model.dt_s);
  imu_decimation_ = static_cast<int>(std::lround(ratio));
  if (imu_decimation_ < 1 || std::abs(ratio - imu_decimation_) > 1e-9) {
    throw std::invalid_argument("imu.rate_hz must divide the physics rate 1/sim.dt_s");
  }
  reset(InitialPose{}, 1);
}

Simulator::~Simulator() = default;

void Simulator::reset(const InitialPose& pose, std::uint64_t seed) {
  state_ = SimState{};
  state_.position_m = pose.position_m;
  state_.velocity_mps = pose.velocity_mps;
  state_.attitude = pose.attitude.normalized();
  state_.angular_velocity_radps = pose.angular_velocity_radps;
  state_.rotor_speed_radps = pose.rotor_speed_radps;
  const dBodyID b = world_->body();
  dBodySetPosition(b, pose.position_m.x(), pose.position_m.y(), pose.position_m.z());
  const dQuaternion q{state_.attitude.w(), state_.attitude.x(), state_.attitude.y(),
                      state_.attitude.z()};
  dBodySetQuaternion(b, q);
  dBodySetLinearVel(b, pose.velocity_mps.x(), pose.velocity_mps.y(), pose.velocity_mps.z());
  const Vec3 w_world = state_.attitude * pose.angular_velocity_radps;
  dBodySetAngularVel(b, w_world.x(), w_world.y(), w_world.z());
  dBodySetForce(b, 0, 0, 0);
  dBodySetTorque(b, 0, 0, 0);
  initWind(env_.wind, deriveSeed(seed, {kStreamWind}), state_.wind);
  initImu(env_.imu, deriveSeed(seed, {kStreamImu}), state_.imu);
  initVibration(state_.vibration);
  state_.wind_mps = env_.wind.mean_mps + state_.wind.gust_mps;
  state_.battery.voltage_v = model_.spec.battery.enabled
                                 ? packVoltage(model_.spec.battery, state_.battery)
                                 : model_.nominal_voltage_v;
  state_.events.out_of_bounds = !inside(env_.bounds, state_.position_m);
  state_.imu_clock = Decimator(imu_decimation_, imu_decimation_);
  // the first sample: what the IMU reads in the initial pose with no acceleration
  sampleImu(env_.imu, 0.0, worldToBody(state_.attitude, Vec3(0, 0, kStandardGravity)),
            state_.angular_velocity_radps, state_.imu);
}

void Simulator::step(const MotorCommand& command) {
  SimState& s = state_;
  const double dt = model_.dt_s;
  s.steps += 1;
  s.time_s = static_cast<double>(s.steps) * dt;
  if (s.diverged) return;  // frozen at the last finite state; the caller reads the flag

  // wind, then the rotors at this step's battery voltage
  s.wind_mps = stepWind(env_.wind, dt, s.wind);
  s.motor_command = command;
  const double voltage_scale =
      model_.spec.battery.enabled ? s.battery.voltage_v / model_.nominal_voltage_v : 1.0;
  advanceRotors(model_, command, voltage_scale, s.rotor_speed_radps);
  const bool vibrating = model_.spec.vibration.enabled();
  if (vibrating) advanceVibration(s.rotor_speed_radps, dt, s.vibration);

  // forces in the body frame, from the body's motion relative to the air
  const Vec3 air_velocity_body = worldToBody(s.attitude, s.velocity_mps - s.wind_mps);
  const BodyWrench rotors = rotorWrench(model_, s.rotor_speed_radps, air_velocity_body);
  const Vec3 force = rotors.force_n + bodyDrag(model_, air_velocity_body);
  // ODE aborts the process on a non-finite quaternion, so nothing non-finite may reach it
  if (!finite(force) || !finite(rotors.torque_nm) ||
      force.squaredNorm() > kMaxWrench * kMaxWrench ||
      rotors.torque_nm.squaredNorm() > kMaxWrench * kMaxWrench) {
    s.diverged = true;
    return;
  }
  const dBodyID b = world_->body();
  dBodyAddRelForce(b, force.x(), force.y(), force.z());
  dBodyAddRelTorque(b, rotors.torque_nm.x(), rotors.torque_nm.y(), rotors.torque_nm.z());

  // ground contact only when the body is close enough to touch
  int contacts = 0;
  if (env_.ground && s.position_m.z() < world_->bodyRadius() + 0.05)
    contacts = world_->collideWithGround();
  world_->step(dt);

  // mirror ODE's state as the truth
  const Vec3 position = toVec3(dBodyGetPosition(b));
  const Vec3 velocity = toVec3(dBodyGetLinearVel(b));
  const dReal* q = dBodyGetQuaternion(b);
  const Quat attitude = Quat(q[0], q[1], q[2], q[3]).normalized();
  const Vec3 angular_world = toVec3(dBodyGetAngularVel(b));
  if (!finite(position) || !finite(velocity) || !finite(angular_world) ||
      !std::isfinite(attitude.w())) {
    s.diverged = true;
    return;
  }
  const double touchdown_speed = -s.velocity_mps.z();
  s.acceleration_mps2 = (velocity - s.velocity_mps) / dt;
  s.position_m = position;
  s.velocity_mps = velocity;
  s.attitude = attitude;
  s.angular_velocity_radps = worldToBody(attitude, angular_world);

  // events
  const bool touching = contacts > 0;
  if (touching) {
    if (s.events.airborne_s >= kTouchdownDebounceS) {
      ++s.events.ground_touchdowns;
      s.events.max_impact_speed_mps = std::max(s.events.max_impact_speed_mps, touchdown_speed);
    }
    s.events.airborne_s = 0;
  } else {
    s.events.airborne_s += dt;
  }
  s.events.on_ground = touching;
  const bool out = !inside(env_.bounds, position);
  if (out && !s.events.out_of_bounds) ++s.events.boundary_exits;
  s.events.out_of_bounds = out;

  // battery: shaft power drawn through the pack's internal resistance
  if (model_.spec.battery.enabled) {
    const auto& bs = model_.spec.battery;
    s.battery.current_a = rotors.power_w / (bs.efficiency * std::max(s.battery.voltage_v, 1e-3));
    s.battery.state_of_charge = std::max(
        0.0, s.battery.state_of_charge - s.battery.current_a * dt / (bs.capacity_ah * 3600.0));
    s.battery.voltage_v = packVoltage(bs, s.battery);
  }

  // IMU at its own rate: specific force and body rates of this step
  if (s.imu_clock.tick()) {
    Vec3 specific_force = specificForceBody(attitude, s.acceleration_mps2);
    Vec3 rates = s.angular_velocity_radps;
    if (vibrating) {
      const VibrationSample shake = vibrationAt(model_, s.rotor_speed_radps, s.vibration);
      specific_force += shake.specific_force_mps2;
      rates += shake.rates_radps;
    }
    sampleImu(env_.imu, s.time_s, specific_force, rates, s.imu);
  }
}

}  // namespace sim
