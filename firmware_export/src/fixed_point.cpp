#include "neatpilot/fwexport/fixed_point.hpp"

#include <cmath>
#include <limits>

namespace fwexport {

double QFormat::resolution() const {
  return std::ldexp(1.0, -frac_bits);
}
double QFormat::maxValue() const {
  return static_cast<double>(std::numeric_limits<std::int32_t>::max()) * resolution();
}

std::int32_t saturate32(std::int64_t v) {
  if (v > std::numeric_limits<std::int32_t>::max()) return std::numeric_limits<std::int32_t>::max();
  if (v < std::numeric_limits<std::int32_t>::min()) return std::numeric_limits<std::int32_t>::min();
  return static_cast<std::int32_t>(v);
}

std::int32_t toFixed(double v, QFormat q) {
  const double scaled = std::nearbyint(std::ldexp(v, q.frac_bits));
  if (std::isnan(scaled)) return 0;
  if (scaled >= static_cast<double>(std::numeric_limits<std::int32_t>::max())) {
    return std::numeric_limits<std::int32_t>::max();
  }
  if (scaled <= static_cast<double>(std::numeric_limits<std::int32_t>::min())) {
    return std::numeric_limits<std::int32_t>::min();
  }
  return static_cast<std::int32_t>(scaled);
}

double fromFixed(std::int32_t v, QFormat q) {
  return std::ldexp(static_cast<double>(v), -q.frac_bits);
}

std::int32_t mulFixed(std::int32_t a, std::int32_t b, QFormat q) {
  const std::int64_t product = static_cast<std::int64_t>(a) * b;
  const std::int64_t half = q.frac_bits > 0 ? (std::int64_t{1} << (q.frac_bits - 1)) : 0;
  return saturate32((product + half) >> q.frac_bits);
}

}  // namespace fwexport
