#include "neatpilot/hil/flight_math.hpp"

#include <algorithm>
#include <cmath>

namespace hil {
namespace {

// Betaflight's Quad X, with the yaw column as it reaches the motors (yaw_motors_reversed off)
// and every axis in FLU: roll right +, pitch nose down +, yaw counter-clockwise +
constexpr double kRoll[4] = {-1, -1, 1, 1};
constexpr double kPitch[4] = {1, -1, 1, -1};
constexpr double kYaw[4] = {1, -1, -1, 1};

}  // namespace

double stickDeflection(double channel_us) {
  return std::clamp((channel_us - 1500.0) / 500.0, -1.0, 1.0);
}

double actualRate(const AxisRates& r, double x) {
  const double centre = 10.0 * r.rc_rate;
  const double max_rate = 10.0 * r.super_rate;
  const double e = r.expo / 100.0;
  const double ax = std::abs(x);
  const double curve = x * x * x * x * x * e + x * (1.0 - e);
  return x * centre + std::max(0.0, max_rate - centre) * ax * curve;
}

double deflectionForRate(const AxisRates& r, double rate_dps) {
  const double full = actualRate(r, 1.0);
  const double want = std::clamp(rate_dps, -full, full);
  const double centre = 10.0 * r.rc_rate;
  const double d = std::max(0.0, 10.0 * r.super_rate - centre);
  if (r.expo == 0) {
    // |rate| = C x + D x^2 for x = |deflection|; the root in the form that does not cancel
    const double a = std::abs(want);
    const double x =
        d > 0 ? 2.0 * a / (centre + std::sqrt(centre * centre + 4.0 * d * a)) : a / centre;
    return std::copysign(std::min(x, 1.0), want);
  }
  double lo = -1, hi = 1;  // the curve is monotonic
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (actualRate(r, mid) < want ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double throttleFromRc(double channel_us, int mincheck_us) {
  const double rc = std::clamp(channel_us, static_cast<double>(mincheck_us), 2000.0);
  return (rc - mincheck_us) / (2000.0 - mincheck_us);
}

double pt3Alpha(double cutoff_hz, double dt_s) {
  return pt1Alpha(cutoff_hz / std::sqrt(std::cbrt(2.0) - 1.0), dt_s);
}

double pt1Alpha(double cutoff_hz, double dt_s) {
  if (cutoff_hz <= 0) return 1.0;
  const double rc = 1.0 / (2.0 * 3.14159265358979323846 * cutoff_hz);
  return dt_s / (rc + dt_s);
}

std::array<double, 4> mixQuadX(const MixerInput& in, double idle, bool airmode) {
  std::array<double, 4> mix{};
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < 4; ++i) {
    mix[i] = in.roll * kRoll[i] + in.pitch * kPitch[i] + in.yaw * kYaw[i];
    lo = std::min(lo, mix[i]);
    hi = std::max(hi, mix[i]);
  }
  const double range = hi - lo;
  double scale = range > 1.0 ? 1.0 / range : 1.0;
  if (!airmode) scale *= std::min(1.0, 0.5 + in.throttle);
  for (auto& m : mix) m *= scale;
  lo *= scale;
  hi *= scale;
  const double throttle = std::clamp(in.throttle, -lo, 1.0 - hi);
  std::array<double, 4> out{};
  for (int i = 0; i < 4; ++i)
    out[i] = idle + (1.0 - idle) * std::clamp(throttle + mix[i], 0.0, 1.0);
  return out;
}

}  // namespace hil
