#pragma once
/// Angle helpers. SWAN works in radians inside; degrees appear only at the human edge.
#include <cmath>

#include "swan/common/types.hpp"

namespace swan {

constexpr double DegToRad(double deg) { return deg * (kPi / 180.0); }
constexpr double RadToDeg(double rad) { return rad * (180.0 / kPi); }

/// Wraps an angle into (−π, π].
inline double WrapPi(double a) {
  if (a > -kPi && a <= kPi) return a;    // the common case, and the same bits remainder() gives
  // One turn out: a ∓ 2π is exact for π ≤ |a| ≤ 4π (Sterbenz), so again the bits of remainder().
  if (a > kPi && a <= 3.0 * kPi) return a - kTwoPi;
  if (a <= -kPi && a > -3.0 * kPi) return a + kTwoPi;
  double r = std::remainder(a, kTwoPi);  // [−π, π]
  return r <= -kPi ? r + kTwoPi : r;
}

/// Wraps an angle into [0, 2π).
inline double WrapTwoPi(double a) {
  double r = std::fmod(a, kTwoPi);
  if (r < 0.0) r += kTwoPi;
  return r >= kTwoPi ? 0.0 : r;
}

/// Continuous unwrapping: the representative of `a` (mod 2π) closest to `prev`.
inline double UnwrapNear(double a, double prev) { return prev + WrapPi(a - prev); }

}  // namespace swan
