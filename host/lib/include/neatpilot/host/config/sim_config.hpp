// Configuration -> the physics module's and the virtual FC's plain specs.
#pragma once

#include "neatpilot/hil/fc/fc_config.hpp"
#include "neatpilot/hil/session/session.hpp"
#include "neatpilot/host/config/config.hpp"
#include "neatpilot/sim/airframe/airframe.hpp"
#include "neatpilot/sim/airframe/randomization.hpp"
#include "neatpilot/sim/simulator.hpp"

namespace host {

sim::AirframeSpec airframeSpecFrom(const Config& c);
sim::EnvironmentSpec environmentFrom(const Config& c);
sim::RandomizationSpec randomizationFrom(const Config& c);
/// Compiles the configured airframe; a spec the physics rejects becomes a ConfigError.
sim::AirframeModel airframeModelFrom(const Config& c);
/// The virtual FC's tune ([fc]); a tune it rejects becomes a ConfigError.
hil::VirtualFcConfig fcConfigFrom(const Config& c);
/// The episode ([scenario]).
hil::SessionSpec sessionSpecFrom(const Config& c);
/// Where an episode starts: on the ground, or hovering at scenario.start_z_m.
sim::InitialPose startPoseFrom(const Config& c, const sim::AirframeModel& model);

}  // namespace host
