// RAII owner of one ODE world: the body, its collision box, the ground plane, contact joints and
// a threading implementation of its own (two worlds sharing ODE's default one abort when
// stepped from two threads).
#pragma once

#include <ode/ode.h>

#include <array>

#include "neatpilot/sim/airframe/airframe.hpp"

namespace sim {

/// Initialises ODE once per process and its collision data once per thread.
void ensureOdeInitialised();

class OdeWorld {
 public:
  static constexpr int kMaxContacts = 4;

  OdeWorld(const AirframeModel& model, double ground_friction);
  ~OdeWorld();
  OdeWorld(const OdeWorld&) = delete;
  OdeWorld& operator=(const OdeWorld&) = delete;

  dWorldID world() const { return world_; }
  dBodyID body() const { return body_; }

  /// Creates this step's ground contacts; returns how many touch.
  int collideWithGround();
  void step(double dt_s);

  /// Distance from the centre of mass to the farthest corner of the collision box.
  double bodyRadius() const { return body_radius_m_; }

 private:
  dWorldID world_ = nullptr;
  dBodyID body_ = nullptr;
  dGeomID box_ = nullptr;
  dGeomID ground_ = nullptr;
  dJointGroupID contacts_ = nullptr;
  bool contacts_pending_ = false;  // joints in contacts_ to empty after the step
  dThreadingImplementationID threading_ = nullptr;
  double friction_ = 0.8;
  double body_radius_m_ = 0;
  std::array<dContact, kMaxContacts> contact_buffer_{};
};

}  // namespace sim
