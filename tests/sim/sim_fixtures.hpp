// Airframes for physics tests, written out so the tests do not depend on configs/.
#pragma once

#include "neatpilot/sim/airframe/airframe.hpp"
#include "neatpilot/sim/simulator.hpp"

namespace simtest {

/// A 500 mm class quad with PX4's gz x500 numbers, without drag, so that the physics tests'
/// closed forms hold.
inline sim::AirframeSpec x500Spec() {
  sim::AirframeSpec s;
  s.name = "x500";
  s.mass_kg = 2.0;
  s.inertia_kgm2 = {0.02167, 0.02167, 0.04};
  s.rotor_x_m = 0.174;
  s.rotor_y_m = 0.174;
  s.thrust_coefficient = 8.54858e-6;
  s.torque_coefficient = 8.54858e-6 * 0.016;
  s.max_rotor_speed_radps = 1000;
  s.motor_tau_up_s = 0.0125;
  s.motor_tau_down_s = 0.025;
  s.collision_box_m = {0.5, 0.5, 0.2};
  s.rotor_drag_coefficient = 0;
  s.body_drag_coefficient = {0, 0, 0};
  return s;
}

inline sim::EnvironmentSpec quietEnvironment() {
  sim::EnvironmentSpec e;
  e.bounds.min_m = {-50, -50, -50};
  e.bounds.max_m = {50, 50, 100};
  return e;
}

inline sim::MotorCommand allMotors(double c) {
  return {c, c, c, c};
}

}  // namespace simtest
