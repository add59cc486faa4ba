#pragma once
/// Angle helpers. SWAN works in radians inside; degrees appear only at the human edge.
#include <cmath>

#include "swan/common/types.hpp"

namespace swan {

constexpr double DegToRad(double deg) { return deg * (kPi / 180.0); }
constexpr double RadToDeg(double rad) { return rad * (180.0 / kPi); }

/// Wraps an angle into (−π, π].
inline double WrapPi(double a) {
  if (a > -kPi && a <= kPi) return a;  // the common case, and the same bits remainder() gives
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

/// Largest |d| the small-angle series below are used for: their first omitted terms (d¹¹/11!,
/// d¹²/12!, d¹⁵/15) are then below 1e-19, far under one rounding of an angle of order 1.
inline constexpr double kSmallAngle = 1.0 / 16.0;

/// sin d and cos d of |d| ≤ kSmallAngle by their Taylor series (no libm call). Step loops use it to
/// carry cos/sin of a slowly moving angle by angle addition.
inline void SinCosSmall(double d, double& s, double& c) {
  const double d2 = d * d;
  s = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0 * (1.0 - d2 / 72.0))));
  c = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0 * (1.0 - d2 / 90.0))));
}

/// Turns the pair (c, s) = (cos a, sin a) into (cos(a + d), sin(a + d)) for |d| ≤ kSmallAngle, by
/// angle addition with SinCosSmall.
inline void AddSmallAngle(double d, double& c, double& s) {
  double sd, cd;
  SinCosSmall(d, sd, cd);
  const double c0 = c;
  c = c0 * cd - s * sd;
  s = s * cd + c0 * sd;
}

/// Calls between direct evaluations for the loops that carry angles or their cos/sin by small
/// increments: it bounds the random walk of the rounding (a few ulps in the tests).
inline constexpr int kCarryRefresh = 1024;

/// The protocol every fixed-rate loop follows that carries angles, or their cosines and sines,
/// from one call to the next by small increments instead of evaluating them again (the attitude
/// angles, the thrust IK's orientation terms, the plant's joint trigonometry). A call carries when
/// CanCarry() and its increments are small; otherwise it evaluates directly. Either way it ends
/// with Close(), which counts the carried calls since the last direct evaluation, so that after
/// `refresh` of them the next call evaluates directly and the rounding cannot walk far.
struct CarriedAngle {
  bool valid{false};  ///< what the last call stored may be carried from
  int age{0};         ///< carried calls since the last direct evaluation

  bool CanCarry(int refresh = kCarryRefresh) const { return valid && age < refresh; }
  /// Ends a call that carried (age + 1) or evaluated directly (age 0); `valid_next` says whether
  /// the next call may carry from what this one stored.
  void Close(bool carried, bool valid_next) {
    age = carried ? age + 1 : 0;
    valid = valid_next;
  }
};

/// atan u of |u| ≤ kSmallAngle by its series u − u³/3 + u⁵/5 − … (terms to u¹³).
inline double AtanSmall(double u) {
  const double u2 = u * u;
  return u * (1.0 - u2 * (1.0 / 3.0 -
                          u2 * (1.0 / 5.0 - u2 * (1.0 / 7.0 - u2 * (1.0 / 9.0 - u2 * (1.0 / 11.0 - u2 / 13.0))))));
}

/// The angle from the direction (xp, yp) to the direction (x, y), neither need be unit, when it is
/// at most kSmallAngle (then true, with *angle = atan of its tangent); false otherwise.
inline bool SmallTurn(double xp, double yp, double x, double y, double* angle) {
  const double c = x * xp + y * yp, s = y * xp - x * yp;
  if (!(c > 0.0 && std::abs(s) <= kSmallAngle * c)) return false;
  *angle = AtanSmall(s / c);
  return true;
}

/// Continuous unwrapping: the representative of `a` (mod 2π) closest to `prev`.
inline double UnwrapNear(double a, double prev) { return prev + WrapPi(a - prev); }

}  // namespace swan
