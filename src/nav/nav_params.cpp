// Navigation tuning check and the chi-square quantile of the innovation gate (docs/navigation.md).
#include "swan/nav/nav_params.hpp"

#include <cmath>
#include <stdexcept>

#include "swan/common/bounds_check.hpp"

namespace swan {
namespace {

/// Regularised lower incomplete gamma P(a, x): series for x < a + 1, Lentz continued fraction for
/// the complement otherwise (Numerical Recipes §6.2).
double GammaP(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double log_front = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1.0) {
    double term = 1.0 / a, sum = term, ap = a;
    for (int n = 0; n < 10000; ++n) {
      ap += 1.0;
      term *= x / ap;
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-16) break;
    }
    return sum * std::exp(log_front);
  }
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 10000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-16) break;
  }
  return 1.0 - std::exp(log_front) * h;
}

}  // namespace

void CheckNavParams(const NavParams& p, std::vector<Violation>& out) { CheckBounds("navigation", p, out); }

double ChiSquareQuantile(double p, int dof) {
  if (!(p > 0.0 && p < 1.0) || dof < 1) throw std::invalid_argument("ChiSquareQuantile: need 0 < p < 1 and dof >= 1");
  const double k = dof;
  double lo = 0.0, hi = k + 10.0 * std::sqrt(2.0 * k) + 50.0;
  while (GammaP(0.5 * k, 0.5 * hi) < p) hi *= 2.0;
  for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (GammaP(0.5 * k, 0.5 * mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace swan
