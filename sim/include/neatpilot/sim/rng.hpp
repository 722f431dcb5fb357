// Deterministic random numbers: one seed decides a run, and every consumer draws from its own
// stream derived from (seed, stream ids), so adding a consumer never shifts another's numbers.
#pragma once

#include <cmath>
#include <cstdint>
#include <initializer_list>

namespace sim {

/// SplitMix64 step: the standard way to expand one 64-bit seed into well-mixed words.
constexpr std::uint64_t splitMix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// A seed for one stream, e.g. deriveSeed(run_seed, {generation, genome_id, trial, kStreamImu}).
constexpr std::uint64_t deriveSeed(std::uint64_t seed, std::initializer_list<std::uint64_t> ids) {
  std::uint64_t state = seed;
  std::uint64_t h = splitMix64(state);
  for (std::uint64_t id : ids) {
    state = h ^ (id + 0x632BE59BD9B4E019ull);
    h = splitMix64(state);
  }
  return h;
}

/// xoshiro256++ (Blackman and Vigna): small state, fast, good statistics. Plain data, copyable.
class Rng {
 public:
  Rng() { reseed(1); }
  explicit Rng(std::uint64_t seed) { reseed(seed); }
  void reseed(std::uint64_t seed) {
    for (auto& w : s_) w = splitMix64(seed);
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[0] + s_[3], 23) + s_[0];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform in (0, 1]: safe to take the log of.
  double uniformPositive() { return static_cast<double>((next() >> 11) + 1) * 0x1.0p-53; }
  /// Standard normal by the ziggurat method (Marsaglia and Tsang, in Doornik's 128-layer form):
  /// nearly every draw costs one random word and a comparison.
  double normal();

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4]{};
};

/// Stream ids inside one episode.
inline constexpr std::uint64_t kStreamImu = 1;
inline constexpr std::uint64_t kStreamWind = 2;
inline constexpr std::uint64_t kStreamRandomize = 3;
inline constexpr std::uint64_t kStreamTask = 4;  // what a task varies per episode (a course)

}  // namespace sim
