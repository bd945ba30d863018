#pragma once
// Small deterministic random numbers for the synthetic sequence. std::normal_distribution's
// output differs between standard libraries; these do not, so a seed gives the same dataset
// everywhere.
#include <cmath>
#include <cstdint>

namespace deckloc::sim {

// SplitMix64 (Steele, Lea, Flood 2014): a fast 64-bit generator whose output mixer is also a
// good hash of its input.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1): the top 53 bits as a double mantissa.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal by Box-Muller; 1 - uniform() is in (0, 1], so the log is finite.
  double gaussian() {
    constexpr double kTwoPi = 6.283185307179586;
    const double radius = std::sqrt(-2.0 * std::log(1.0 - uniform()));
    return radius * std::cos(kTwoPi * uniform());
  }

 private:
  std::uint64_t state_;
};

// A seed for an independent stream: the same (seed, stream) always gives the same numbers.
inline std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  return SplitMix64(seed ^ (stream * 0xD1B54A32D192ED03ull)).next();
}

}  // namespace deckloc::sim
