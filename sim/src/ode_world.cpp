#include "ode_world.hpp"

#include <mutex>

namespace sim {

// ODE's library init is process-wide and not thread-safe: do it once, before any world exists
void ensureOdeInitialised() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  // and every thread that calls into ODE needs its own collision data
  thread_local bool thread_ready = false;
  if (!thread_ready) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    thread_ready = true;
  }
}

OdeWorld::OdeWorld(const AirframeModel& model, double ground_friction)
    : friction_(ground_friction) {
  ensureOdeInitialised();
  world_ = dWorldCreate();
  threading_ = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(world_, dThreadingImplementationGetFunctions(threading_),
                                       threading_);
  dWorldSetGravity(world_, 0, 0, -kStandardGravity);
  body_ = dBodyCreate(world_);
  dMass mass;
  const auto& s = model.spec;
  dMassSetParameters(&mass, s.mass_kg, 0, 0, 0, s.inertia_kgm2.x(), s.inertia_kgm2.y(),
                     s.inertia_kgm2.z(), 0, 0, 0);
  dBodySetMass(body_, &mass);
  box_ = dCreateBox(nullptr, s.collision_box_m.x(), s.collision_box_m.y(), s.collision_box_m.z());
  dGeomSetBody(box_, body_);
  ground_ = dCreatePlane(nullptr, 0, 0, 1, 0);
  contacts_ = dJointGroupCreate(0);
  body_radius_m_ = 0.5 * s.collision_box_m.norm();
}

OdeWorld::~OdeWorld() {
  dJointGroupDestroy(contacts_);
  dGeomDestroy(ground_);
  dGeomDestroy(box_);
  dBodyDestroy(body_);
  dWorldSetStepThreadingImplementation(world_, nullptr, nullptr);
  dThreadingFreeImplementation(threading_);
  dWorldDestroy(world_);
}

int OdeWorld::collideWithGround() {
  const int n = dCollide(box_, ground_, kMaxContacts, &contact_buffer_[0].geom, sizeof(dContact));
  for (int i = 0; i < n; ++i) {
    dContact& c = contact_buffer_[static_cast<std::size_t>(i)];
    c.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
    c.surface.mu = friction_;
    c.surface.soft_erp = 0.3;
    c.surface.soft_cfm = 1e-5;
    const dJointID j = dJointCreateContact(world_, contacts_, &c);
    dJointAttach(j, body_, nullptr);
  }
  contacts_pending_ = contacts_pending_ || n > 0;
  return n;
}

void OdeWorld::step(double dt_s) {
  dWorldStep(world_, dt_s);
  if (contacts_pending_) dJointGroupEmpty(contacts_);
  contacts_pending_ = false;
}

}  // namespace sim
