// A virtual FC in lockstep behind the loopback link, and the x500 to fly with it: the rig of
// the INAV HITL and session tests.
#pragma once

#include "../sim/sim_fixtures.hpp"
#include "neatpilot/hil/backends/inav_hitl_backend.hpp"
#include "neatpilot/hil/backends/loopback_link.hpp"
#include "neatpilot/hil/fc/virtual_fc.hpp"
#include "neatpilot/sim/simulator.hpp"

namespace hiltest {

struct Rig {
  hil::VirtualFcRuntime rt = hil::compileFcConfig({});
  hil::VirtualFc fc{rt, true};
  hil::LoopbackLink link{fc};
  sim::AirframeModel model = sim::compileAirframe(simtest::x500Spec(), 0.001);
  sim::EnvironmentSpec env;
  sim::Simulator sim{model, env};
  hil::InavHitlOptions options() const {
    hil::InavHitlOptions o;
    o.lockstep = true;
    o.period_s = rt.dt_s;
    o.client.measure_rtt = false;
    return o;
  }
  // the quad on the ground and the FC just powered on, as before a flight
  void readyOnGround() {
    ground();
    fc.reboot();
  }
  void ground() {
    sim::InitialPose p;
    p.position_m = {0, 0, 0.1};
    sim.reset(p, 3);
  }
};

}  // namespace hiltest
