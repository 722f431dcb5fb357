#include "neatpilot/sim/sensors/vibration.hpp"

#include <cmath>

#include "neatpilot/sim/units.hpp"

namespace sim {

void initVibration(VibrationState& state) {
  // the golden angle apart: at equal speeds no axis cancels by the frame's symmetry, as a
  // quarter turn would make the rotors' pitch terms cancel
  constexpr double kGoldenAngleRad = 2.399963229728653;
  for (int i = 0; i < kMotorCount; ++i) state.phase_rad[i] = kGoldenAngleRad * i;
}

void advanceVibration(const std::array<double, kMotorCount>& rotor_speed_radps, double dt_s,
                      VibrationState& state) {
  constexpr double kTurn = 2.0 * kPi;
  for (int i = 0; i < kMotorCount; ++i) {
    double& p = state.phase_rad[i];
    p += std::abs(rotor_speed_radps[i]) * dt_s;
    if (p >= kTurn) p -= kTurn * std::floor(p / kTurn);  // kept small: sin's argument stays exact
  }
}

VibrationSample vibrationAt(const AirframeModel& model,
                            const std::array<double, kMotorCount>& rotor_speed_radps,
                            const VibrationState& state) {
  const VibrationSpec& v = model.spec.vibration;
  VibrationSample out;
  if (!v.enabled()) return out;
  const double gyro_radps = v.gyro_dps * kDegToRad;
  for (int i = 0; i < kMotorCount; ++i) {
    const double q = rotor_speed_radps[i] / model.spec.max_rotor_speed_radps;
    const double scale = q * q;
    const double phase = state.phase_rad[i];
    const double c1 = std::cos(phase), s1 = model.spin[i] * std::sin(phase);
    const double axial = std::sin(phase) + v.blade_pass_ratio * std::sin(2.0 * phase);
    // the arm's direction in the rotor plane
    const Vec3& p = model.rotor_position_m[i];
    const double arm = std::hypot(p.x(), p.y());
    const double ax = p.x() / arm, ay = p.y() / arm;
    out.specific_force_mps2 +=
        scale * v.acc_mps2 * Vec3(c1, s1, v.blade_pass_ratio * std::sin(2.0 * phase));
    out.rates_radps += scale * gyro_radps * Vec3(ay * axial, -ax * axial, ax * s1 - ay * c1);
  }
  return out;
}

}  // namespace sim
