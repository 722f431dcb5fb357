// Configuration -> the physics module's plain specs.
#pragma once

#include "neatpilot/host/config.hpp"
#include "neatpilot/sim/airframe.hpp"
#include "neatpilot/sim/randomization.hpp"
#include "neatpilot/sim/simulator.hpp"

namespace host {

sim::AirframeSpec airframeSpecFrom(const Config& c);
sim::EnvironmentSpec environmentFrom(const Config& c);
sim::RandomizationSpec randomizationFrom(const Config& c);
/// Compiles the configured airframe; a spec the physics rejects becomes a ConfigError.
sim::AirframeModel airframeModelFrom(const Config& c);

}  // namespace host
