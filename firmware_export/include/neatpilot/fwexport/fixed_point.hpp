// Fixed-point helpers that the exporter and its verification share: the host-side model of the
// integer arithmetic the generated C performs.
#pragma once

#include <cstdint>

namespace fwexport {

/// A signed Q format with `frac_bits` fractional bits in an int32.
struct QFormat {
  int frac_bits = 16;
  double resolution() const;
  double maxValue() const;  // largest representable value
};

/// Nearest representable value, saturated to the int32 range.
std::int32_t toFixed(double v, QFormat q);
double fromFixed(std::int32_t v, QFormat q);

/// a * b with an int64 product, one round-half-up shift and saturation, as the generated C does.
std::int32_t mulFixed(std::int32_t a, std::int32_t b, QFormat q);

/// Saturates an int64 accumulator into int32.
std::int32_t saturate32(std::int64_t v);

}  // namespace fwexport
