#include "neatpilot/sim/rng.hpp"

#include <array>
#include <cmath>

namespace sim {
namespace {

// 128 layers of equal area under the normal density; r is where the tail begins, v each layer's
// area
constexpr int kLayers = 128;
constexpr double kTailStart = 3.442619855899;
constexpr double kLayerArea = 9.91256303526217e-3;

struct ZigguratTables {
  std::array<double, kLayers + 1> x{};  // layer edges, x[0] the base layer's equivalent width
  std::array<double, kLayers> ratio{};  // x[i + 1] / x[i]: the part of layer i inside the density
};

ZigguratTables buildTables() {
  ZigguratTables t;
  double f = std::exp(-0.5 * kTailStart * kTailStart);
  t.x[0] = kLayerArea / f;
  t.x[1] = kTailStart;
  t.x[kLayers] = 0.0;
  for (int i = 2; i < kLayers; ++i) {
    t.x[i] = std::sqrt(-2.0 * std::log(kLayerArea / t.x[i - 1] + f));
    f = std::exp(-0.5 * t.x[i] * t.x[i]);
  }
  for (int i = 0; i < kLayers; ++i) t.ratio[i] = t.x[i + 1] / t.x[i];
  return t;
}

const ZigguratTables& tables() {
  static const ZigguratTables t = buildTables();  // immutable once built
  return t;
}

}  // namespace

double Rng::normal() {
  const ZigguratTables& t = tables();
  for (;;) {
    const std::uint64_t word = next();
    const double u = 2.0 * (static_cast<double>(word >> 11) * 0x1.0p-53) - 1.0;
    const int i = static_cast<int>(word & (kLayers - 1));
    // inside the layer's rectangle: accept at once
    if (std::abs(u) < t.ratio[i]) return u * t.x[i];
    if (i == 0) {
      // the base layer's overhang is the tail beyond r: Marsaglia's exponential rejection
      double x, y;
      do {
        x = std::log(uniformPositive()) / kTailStart;
        y = std::log(uniformPositive());
      } while (-2.0 * y < x * x);
      return u < 0 ? x - kTailStart : kTailStart - x;
    }
    // in the wedge between the rectangle and the curve
    const double x = u * t.x[i];
    const double f0 = std::exp(-0.5 * (t.x[i] * t.x[i] - x * x));
    const double f1 = std::exp(-0.5 * (t.x[i + 1] * t.x[i + 1] - x * x));
    if (f1 + uniform() * (f0 - f1) < 1.0) return x;
  }
}

}  // namespace sim
