// The floor under any physics step: one bare ODE rigid body (the x500's mass, no forces but
// gravity, no contact) stepped with dWorldStep at dt. The closed-loop benchmark reports its own
// speed against this one, measured in the same run, so machine speed cancels out.
#pragma once

namespace sim {

/// Wall seconds for `sim_seconds` of bare-body steps at `dt_s` (the best of `rounds`).
double odeFloorWallSeconds(double sim_seconds, double dt_s, int rounds = 3);

}  // namespace sim
