#pragma once
/// Portable random numbers: the same seed gives the same numbers on every platform and standard
/// library, because only integer arithmetic, IEEE operations and std::log/std::sqrt are used
/// (docs/reliability.md, determinism).
#include <cmath>
#include <cstdint>

namespace swan {

/// SplitMix64's output function: a bijective mix of 64 bits.
constexpr std::uint64_t SplitMix64Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// One step of the SplitMix64 generator (Steele, Lea and Flood 2014): advances `state` by the
/// golden-ratio increment and returns the mixed value.
constexpr std::uint64_t SplitMix64Next(std::uint64_t& state) {
  state += 0x9E3779B97F4A7C15ULL;
  return SplitMix64Mix(state);
}

/// Standard normal numbers by Marsaglia's polar method: a point (u, v) uniform in the unit disc is
/// drawn by rejection (accepted with probability π/4), and s = u² + v² turns it into two
/// independent normals u·f, v·f with f = sqrt(−2 ln s / s): exact, like Box–Muller, without a sine
/// or cosine. The second number of a pair is kept for the next call.
struct PolarNormal {
  double spare{0.0};
  bool has_spare{false};

  /// `symmetric_uniform()` must return numbers uniform in (−1, 1) or [−1, 1).
  template <class SymmetricUniform>
  double Next(SymmetricUniform&& symmetric_uniform) {
    if (has_spare) {
      has_spare = false;
      return spare;
    }
    double u = 0.0, v = 0.0, s = 0.0;
    do {
      u = symmetric_uniform();
      v = symmetric_uniform();
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    spare = v * f;
    has_spare = true;
    return u * f;
  }
};

}  // namespace swan
