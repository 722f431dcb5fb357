// How far a flight controller's own attitude and altitude estimates stray from the truth: the
// check that our synthetic IMU and baro mean to real firmware what they mean to the simulator.
#pragma once

#include <cstdint>

#include "neatpilot/hil/backends/fc_backend.hpp"
#include "neatpilot/sim/sim_state.hpp"

namespace hil {

struct EstimateAgreement {
  std::uint64_t attitude_samples = 0;
  double attitude_error_mean_deg = 0;  // mean of the larger of the roll and pitch errors
  double attitude_error_max_deg = 0;
  std::uint64_t banked_samples = 0;  // samples with the true tilt at or above the banked tilt
  double banked_error_max_deg = 0;
  double max_true_tilt_deg = 0;  // over the attitude samples
  std::uint64_t altitude_samples = 0;
  // |estimate - truth|: the FC's altitude as it reports it (INAV counts from where its baro was
  // zeroed, on the ground before arming), the truth from where the quad stood when it armed
  double altitude_error_mean_m = 0;
  double altitude_error_max_m = 0;
};

/// Accumulates an EstimateAgreement over the exchanges of one flight.
class EstimateComparer {
 public:
  explicit EstimateComparer(double banked_deg) : banked_deg_(banked_deg) {}
  /// One exchange: the truth the sensors were made from and what the FC replied.
  void add(const sim::SimState& truth, const FcOutput& fc);
  EstimateAgreement result() const;

 private:
  double banked_deg_;
  EstimateAgreement a_;
  double attitude_error_sum_ = 0, altitude_error_sum_ = 0;
  bool have_altitude_origin_ = false;
  double truth_origin_m_ = 0;
};

}  // namespace hil
