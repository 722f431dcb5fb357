// A pilot: reads the IMU (and, for the baseline, ground truth) and moves four sticks.
#pragma once

#include "neatpilot/sim/sensors/imu_model.hpp"
#include "neatpilot/sim/sim_state.hpp"

namespace hil {

struct PilotInput {
  double time_s = 0;
  const sim::ImuSample* imu = nullptr;
  const sim::SimState* truth = nullptr;  // only hand-written reference pilots may read this
  sim::Vec3 target_m{0, 0, 1};
};

/// Stick positions in microseconds (1000..2000, centre 1500).
struct Sticks {
  double roll_us = 1500;
  double pitch_us = 1500;
  double yaw_us = 1500;
  double throttle_us = 1000;
  // AUX2 high once the FC has armed: a network built into the firmware takes the sticks
  bool firmware_network = false;
};

class Pilot {
 public:
  virtual ~Pilot() = default;
  virtual void reset() {}
  virtual Sticks act(const PilotInput& in) = 0;
};

/// Centre sticks, throttle low: the host's part when the pilot runs on board the FC.
class CentredSticksPilot final : public Pilot {
 public:
  Sticks act(const PilotInput&) override { return Sticks{}; }
};

/// The host's part when the network is built into the FC's firmware (neatpilot firmware
/// build): it arms with the sticks centred and the throttle low, then raises AUX2, which hands
/// the sticks to the network.
class FirmwareNetworkPilot final : public Pilot {
 public:
  Sticks act(const PilotInput&) override {
    Sticks s;
    s.firmware_network = true;
    return s;
  }
};

}  // namespace hil
