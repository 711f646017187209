#pragma once
// Portable random numbers for the simulator: the same seed gives the same trial on every platform
// and standard library. std::mt19937_64's output sequence is fixed by the C++ standard; the
// standard distributions (std::normal_distribution, std::uniform_real_distribution) are not, so
// the transforms are written out here.
#include <cmath>
#include <cstdint>
#include <random>
#include <string_view>

#include "rameno/math/angle.hpp"

namespace rameno::sim::detail {

/// SplitMix64 finaliser: spreads a seed and a stream id into independent engine seeds.
inline std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// FNV-1a of a name, for per-motion streams.
inline std::uint64_t name_hash(std::string_view s) {
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ull;
  }
  return h;
}

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n) (n ≥ 1), by rejection so that every value is equally likely.
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
    std::uint64_t v;
    do v = engine_();
    while (v >= limit);
    return v % n;
  }
  /// Standard normal by the Box–Muller transform (both outputs used in turn).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(math::kTwoPi * u2);
    has_spare_ = true;
    return r * std::cos(math::kTwoPi * u2);
  }
  /// Normal with standard deviation sd, redrawn until within ±limit·sd (limit > 0).
  double truncated_normal(double sd, double limit) {
    for (;;) {
      const double z = normal();
      if (std::abs(z) <= limit) return sd * z;
    }
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace rameno::sim::detail
