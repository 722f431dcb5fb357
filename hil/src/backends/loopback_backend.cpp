#include "neatpilot/hil/backends/loopback_backend.hpp"

namespace hil {

InavHitlOptions LoopbackBackend::loopbackOptions(InavHitlOptions o, double period_s) {
  o.lockstep = true;
  o.period_s = period_s;
  o.client.measure_rtt = false;  // no clock reads: in lockstep time is the step count
  o.client.stop = nullptr;
  return o;
}

LoopbackBackend::LoopbackBackend(const VirtualFcConfig& config, InavHitlOptions options)
    : runtime_(compileFcConfig(config)),
      fc_(runtime_, true),
      link_(fc_),
      inav_(link_, loopbackOptions(std::move(options), runtime_.dt_s)) {}

void LoopbackBackend::start() {
  fc_.reboot();
  inav_.start();
}

}  // namespace hil
