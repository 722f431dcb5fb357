#include "neatpilot/sim/ode_floor.hpp"

#include <ode/ode.h>

#include "ode_world.hpp"

#include <algorithm>
#include <chrono>

namespace sim {

double odeFloorWallSeconds(double sim_seconds, double dt_s, int rounds) {
  ensureOdeInitialised();
  const dWorldID world = dWorldCreate();
  dWorldSetGravity(world, 0, 0, -9.80665);
  const dBodyID body = dBodyCreate(world);
  dMass m;
  dMassSetBoxTotal(&m, 2.0, 0.5, 0.5, 0.2);
  dBodySetMass(body, &m);
  const auto steps = static_cast<long>(sim_seconds / dt_s);
  double best = 1e300;
  for (int r = 0; r < rounds; ++r) {
    dBodySetPosition(body, 0, 0, 1000);
    dBodySetLinearVel(body, 0, 0, 0);
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < steps; ++k) dWorldStep(world, dt_s);
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  dWorldDestroy(world);
  return best;
}

}  // namespace sim
