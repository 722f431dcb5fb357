#include "neatpilot/hil/session/estimate_agreement.hpp"

#include <algorithm>
#include <cmath>

#include "neatpilot/sim/frames.hpp"
#include "neatpilot/sim/units.hpp"

namespace hil {
namespace {

using sim::kRadToDeg;

// the smallest signed difference of two angles in degrees
double angleError(double a_deg, double b_deg) {
  return std::remainder(a_deg - b_deg, 360.0);
}

}  // namespace

void EstimateComparer::add(const sim::SimState& truth, const FcOutput& fc) {
  if (!fc.armed) return;
  if (fc.has_attitude_estimate) {
    const auto e = sim::eulerFromQuat(truth.attitude);
    const double error =
        std::max(std::abs(angleError(fc.estimate_roll_deg, e.roll_rad * kRadToDeg)),
                 std::abs(angleError(fc.estimate_pitch_deg, e.pitch_rad * kRadToDeg)));
    const double up_z = (truth.attitude * sim::Vec3::UnitZ()).z();
    const double tilt_deg = std::acos(std::clamp(up_z, -1.0, 1.0)) * kRadToDeg;
    ++a_.attitude_samples;
    attitude_error_sum_ += error;
    a_.attitude_error_max_deg = std::max(a_.attitude_error_max_deg, error);
    a_.max_true_tilt_deg = std::max(a_.max_true_tilt_deg, tilt_deg);
    if (tilt_deg >= banked_deg_) {
      ++a_.banked_samples;
      a_.banked_error_max_deg = std::max(a_.banked_error_max_deg, error);
    }
  }
  if (fc.has_altitude_estimate) {
    // not the estimate's own first value as its zero: an estimate still on its way down from
    // the last flight would shift every later sample by its offset
    if (!have_altitude_origin_) {
      have_altitude_origin_ = true;
      truth_origin_m_ = truth.position_m.z();
    }
    const double error =
        std::abs(fc.estimate_altitude_m - (truth.position_m.z() - truth_origin_m_));
    ++a_.altitude_samples;
    altitude_error_sum_ += error;
    a_.altitude_error_max_m = std::max(a_.altitude_error_max_m, error);
  }
}

EstimateAgreement EstimateComparer::result() const {
  EstimateAgreement r = a_;
  if (r.attitude_samples) {
    r.attitude_error_mean_deg = attitude_error_sum_ / static_cast<double>(r.attitude_samples);
  }
  if (r.altitude_samples) {
    r.altitude_error_mean_m = altitude_error_sum_ / static_cast<double>(r.altitude_samples);
  }
  return r;
}

}  // namespace hil
