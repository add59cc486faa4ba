// The free-heading hold's aim with the hull's drag model (math.md §6.7).
#include "swan/control/hold_aim.hpp"

#include <cmath>

#include "swan/common/angles.hpp"
#include "swan/control/guidance.hpp"

namespace swan {

namespace {

constexpr int kScanSteps = 36;       // samples of the ±90° window searched for a sign change
constexpr int kBisectionSteps = 30;  // halvings of a bracketing 5° step: below 1e-9 rad

}  // namespace

double HullAxialThrust(double heading, const Vec3& f, const Vec3& w, double d2x) {
  const double wu = ToPlane(w).dot(HeadingDir(heading));
  return ToPlane(f).dot(HeadingDir(heading)) + d2x * wu * std::abs(wu);
}

double HullDragAim(const Vec3& f, const Vec3& w, double d2x, double d2y, double softening, double guess) {
  // The force across the hull must come from the cross-flow drag alone: thrust acts along u.
  const auto residual = [&](double heading) {
    const Vec2 n = LeftNormal(heading);
    const double wn = ToPlane(w).dot(n);
    return ToPlane(f).dot(n) + d2y * wn * std::sqrt(wn * wn + softening * softening);
  };
  double best = guess;
  double best_offset = kPi;  // only roots strictly inside the window count
  double a = guess - 0.5 * kPi;
  double r_a = residual(a);
  for (int i = 1; i <= kScanSteps; ++i) {
    const double b = guess - 0.5 * kPi + kPi * i / kScanSteps;
    const double r_b = residual(b);
    if ((r_a <= 0.0) != (r_b <= 0.0)) {
      double lo = a, hi = b, r_lo = r_a;
      for (int k = 0; k < kBisectionSteps; ++k) {
        const double mid = 0.5 * (lo + hi);
        const double r_mid = residual(mid);
        if ((r_mid <= 0.0) == (r_lo <= 0.0)) {
          lo = mid;
          r_lo = r_mid;
        } else {
          hi = mid;
        }
      }
      const double root = 0.5 * (lo + hi);
      if (std::abs(root - guess) < best_offset) {
        best_offset = std::abs(root - guess);
        best = root;
      }
    }
    a = b;
    r_a = r_b;
  }
  // The residual is odd under a half turn (n → −n), so the root's other end is a root too: take
  // the end the thrust pushes forward along.
  if (HullAxialThrust(best, f, w, d2x) < 0.0) best += kPi;
  return WrapPi(best);
}

}  // namespace swan
