#include "neatpilot/hil/fc/flight_math.hpp"

#include <algorithm>
#include <cmath>

#include "neatpilot/sim/units.hpp"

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

double inavExpo(double x, double expo) {
  const double e = expo / 100.0;
  return x * (1.0 - e + e * x * x);
}

double angleTargetDeg(const VirtualFcConfig& c, std::size_t axis, double deflection) {
  if (c.model == FcModel::Inav) return c.angle_limit_deg * inavExpo(deflection, c.inav_rc_expo);
  const auto& r = c.rates[axis];
  return c.angle_limit_deg * actualRate(r, deflection) / actualRate(r, 1.0);
}

namespace {

// the deflection whose INAV expo is `share` of full stick: monotonic for expo up to 100
double inavDeflectionFor(double share, double expo) {
  const double want = std::clamp(share, -1.0, 1.0);
  double lo = -1, hi = 1;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (inavExpo(mid, expo) < want ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double deflectionForAngle(const VirtualFcConfig& c, std::size_t axis, double angle_deg) {
  const double want = std::clamp(angle_deg / c.angle_limit_deg, -1.0, 1.0);
  if (c.model == FcModel::Inav) return inavDeflectionFor(want, c.inav_rc_expo);
  const auto& r = c.rates[axis];
  return deflectionForRate(r, want * actualRate(r, 1.0));
}

double acroRateDps(const VirtualFcConfig& c, std::size_t axis, double deflection) {
  if (c.model == FcModel::Inav && axis < 2) {
    return c.inav_max_rate_dps * inavExpo(deflection, c.inav_rc_expo);
  }
  if (c.model == FcModel::Inav && c.inav_yaw_rate_dps > 0) {
    return c.inav_yaw_rate_dps * inavExpo(deflection, c.inav_rc_yaw_expo);
  }
  return actualRate(c.rates[axis], deflection);
}

double deflectionForAcroRate(const VirtualFcConfig& c, std::size_t axis, double rate_dps) {
  if (c.model == FcModel::Inav && axis < 2) {
    return inavDeflectionFor(rate_dps / c.inav_max_rate_dps, c.inav_rc_expo);
  }
  if (c.model == FcModel::Inav && c.inav_yaw_rate_dps > 0) {
    return inavDeflectionFor(rate_dps / c.inav_yaw_rate_dps, c.inav_rc_yaw_expo);
  }
  return deflectionForRate(c.rates[axis], rate_dps);
}

double throttleFromRc(double channel_us, int mincheck_us) {
  const double rc = std::clamp(channel_us, static_cast<double>(mincheck_us), 2000.0);
  return (rc - mincheck_us) / (2000.0 - mincheck_us);
}

double pt2Alpha(double cutoff_hz, double dt_s) {
  return pt1Alpha(cutoff_hz * 1.553773974, dt_s);
}

double dynamicLowpassHz(double throttle, double min_hz, double max_hz, double expo) {
  const double curve = throttle * (1 - throttle) * expo / 10.0 + throttle;
  return (max_hz - min_hz) * curve + min_hz;
}

double pt3Alpha(double cutoff_hz, double dt_s) {
  return pt1Alpha(cutoff_hz / std::sqrt(std::cbrt(2.0) - 1.0), dt_s);
}

double pt1Alpha(double cutoff_hz, double dt_s) {
  if (cutoff_hz <= 0) return 1.0;
  const double rc = 1.0 / (2.0 * sim::kPi * cutoff_hz);
  return dt_s / (rc + dt_s);
}

double atan2Approx(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double hi = std::max(ax, ay);
  if (hi == 0) return 0;
  const double t = std::min(ax, ay) / hi;
  const double t2 = t * t;
  // least-squares fit of atan(t) / t in t^2 over [0, 1] (Chebyshev nodes), worst error 2.7e-7
  double r = 0.006838977040496578;
  r = r * t2 - 0.0337151465933228;
  r = r * t2 + 0.07979906292751039;
  r = r * t2 - 0.1324687672142261;
  r = r * t2 + 0.19813049947841133;
  r = r * t2 - 0.33318285764887234;
  r = r * t2 + 0.9999966299495802;
  r *= t;
  if (ay > ax) r = sim::kPi / 2 - r;
  if (x < 0) r = sim::kPi - r;
  return std::signbit(y) ? -r : r;
}

sim::EulerZyx eulerFromQuatApprox(const sim::Quat& q) {
  const sim::Quat n = q.normalized();
  const double w = n.w(), x = n.x(), y = n.y(), z = n.z();
  const double s = std::clamp(2.0 * (w * y - z * x), -1.0, 1.0);
  return {atan2Approx(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y)),
          atan2Approx(s, std::sqrt(1.0 - s * s)),
          atan2Approx(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))};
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
