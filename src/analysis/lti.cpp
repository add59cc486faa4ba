// The LTI toolkit of the analysis layer: frequency response, series connection, zero-order hold,
// delays, closed-loop poles and the margins of a SISO loop (math.md §12.1, §12.4).
#include "swan/analysis/lti.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace swan {
namespace {

using Complex = std::complex<double>;

void RequireSiso(const StateSpace& sys, const char* what) {
  if (sys.inputs() != 1 || sys.outputs() != 1) throw std::invalid_argument(std::string(what) + ": SISO system only");
}

/// Wraps an angle into (−π, π].
double WrapPi(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

/// Bisection of a sign change of f between log-frequencies (a, b): f(a) and f(b) of opposite sign.
template <class F>
double Bisect(F f, double a, double b) {
  double fa = f(a);
  for (int it = 0; it < 200 && b - a > 1e-15 * std::max(1.0, std::abs(a)); ++it) {
    const double m = 0.5 * (a + b);
    const double fm = f(m);
    if (fm == 0.0) return m;
    if ((fm > 0.0) == (fa > 0.0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

/// The frequency range of the search (MarginOptions, 0 = automatic).
std::pair<double, double> SearchRange(const StateSpace& loop, const MarginOptions& o) {
  if (loop.discrete()) {
    const double nyquist = std::numbers::pi / loop.dt;
    return {o.omega_min > 0.0 ? o.omega_min : 1e-6 * nyquist,
            std::min(o.omega_max > 0.0 ? o.omega_max : nyquist, nyquist)};
  }
  double lo = 1e-3, hi = 1e3;
  if (loop.states() > 0) {
    const Eigen::VectorXcd poles = loop.A.eigenvalues();
    for (Eigen::Index k = 0; k < poles.size(); ++k) {
      const double r = std::abs(poles[k]);
      if (r > 1e-12) {
        lo = std::min(lo, r);
        hi = std::max(hi, r);
      }
    }
  }
  lo *= 1e-4;
  hi *= 1e4;
  while (hi < 1e12 && std::abs(FrequencyResponse(loop, hi)) > 1.0) hi *= 10.0;  // a fast crossover
  return {o.omega_min > 0.0 ? o.omega_min : lo, o.omega_max > 0.0 ? o.omega_max : hi};
}

struct Crossings {
  std::vector<double> gain;   ///< |L| = 1
  std::vector<double> phase;  ///< L on the negative real axis
};

/// Crossings on the grid, each refined by bisection in log ω.
Crossings FindCrossings(const StateSpace& loop, double lo, double hi, int per_decade) {
  const auto at = [&](double lw) { return FrequencyResponse(loop, std::exp(lw)); };
  const double a = std::log(lo), b = std::log(hi);
  const int n = std::max(2, static_cast<int>(std::ceil((b - a) / std::log(10.0) * per_decade)) + 1);
  Crossings c;
  const auto mag = [&](double lw) { return std::log(std::abs(at(lw))); };
  const auto imag = [&](double lw) { return at(lw).imag(); };
  // A sampled loop's response is real at the Nyquist frequency: that end point is handled apart.
  const double top = loop.discrete() && hi >= std::numbers::pi / loop.dt * (1.0 - 1e-12) ? b - 1e-9 : b;
  double lw0 = a;
  Complex l0 = at(lw0);
  for (int k = 1; k < n; ++k) {
    const double lw1 = a + (top - a) * k / (n - 1);
    const Complex l1 = at(lw1);
    const double m0 = std::log(std::abs(l0)), m1 = std::log(std::abs(l1));
    if (m0 == 0.0) c.gain.push_back(std::exp(lw0));
    if (m0 * m1 < 0.0) c.gain.push_back(std::exp(Bisect(mag, lw0, lw1)));
    if (l0.imag() * l1.imag() < 0.0 && (l0.real() < 0.0 || l1.real() < 0.0)) {
      const double w = Bisect(imag, lw0, lw1);
      if (at(w).real() < 0.0) c.phase.push_back(std::exp(w));
    }
    lw0 = lw1;
    l0 = l1;
  }
  if (top != b && FrequencyResponse(loop, hi).real() < 0.0) c.phase.push_back(hi);
  return c;
}

}  // namespace

StateSpace MakeGain(double k, double dt) {
  StateSpace s;
  s.A.resize(0, 0);
  s.B.resize(0, 1);
  s.C.resize(1, 0);
  s.D = Eigen::MatrixXd::Constant(1, 1, k);
  s.dt = dt;
  return s;
}

StateSpace MakeDelay(int n, double dt) {
  if (n < 0 || !(dt > 0.0)) throw std::invalid_argument("MakeDelay: n >= 0 samples of a period dt > 0");
  StateSpace s = MakeGain(n == 0 ? 1.0 : 0.0, dt);
  if (n == 0) return s;
  s.A = Eigen::MatrixXd::Zero(n, n);
  for (int k = 1; k < n; ++k) s.A(k, k - 1) = 1.0;
  s.B = Eigen::MatrixXd::Zero(n, 1);
  s.B(0, 0) = 1.0;
  s.C = Eigen::MatrixXd::Zero(1, n);
  s.C(0, n - 1) = 1.0;
  for (int k = 0; k < n; ++k) s.state_names.push_back("u[k-" + std::to_string(k + 1) + "]");
  return s;
}

StateSpace MakeTransferFunction(const std::vector<double>& num, const std::vector<double>& den) {
  if (den.empty() || den.front() == 0.0 || num.size() > den.size()) {
    throw std::invalid_argument("MakeTransferFunction: a proper num/den with a non-zero leading coefficient");
  }
  const int n = static_cast<int>(den.size()) - 1;
  // Normalise: den = s^n + a1 s^(n-1) + ... + an, num padded to n + 1 coefficients.
  std::vector<double> a(den.size()), b(den.size(), 0.0);
  for (std::size_t k = 0; k < den.size(); ++k) a[k] = den[k] / den.front();
  for (std::size_t k = 0; k < num.size(); ++k) b[den.size() - num.size() + k] = num[k] / den.front();
  StateSpace s = MakeGain(b[0], 0.0);
  if (n == 0) return s;
  s.A = Eigen::MatrixXd::Zero(n, n);
  s.B = Eigen::MatrixXd::Zero(n, 1);
  s.C = Eigen::MatrixXd::Zero(1, n);
  for (int k = 0; k + 1 < n; ++k) s.A(k, k + 1) = 1.0;                              // x_k' = x_{k+1}
  for (int k = 0; k < n; ++k) s.A(n - 1, k) = -a[static_cast<std::size_t>(n - k)];  // x_n' = −Σ a x + u
  s.B(n - 1, 0) = 1.0;
  for (int k = 0; k < n; ++k) {
    const std::size_t p = static_cast<std::size_t>(n - k);  // coefficient of s^k
    s.C(0, k) = b[p] - a[p] * b[0];
  }
  return s;
}

std::complex<double> FrequencyResponse(const StateSpace& sys, double omega) {
  RequireSiso(sys, "FrequencyResponse");
  const Complex s = sys.discrete() ? std::exp(Complex(0.0, omega * sys.dt)) : Complex(0.0, omega);
  if (sys.states() == 0) return sys.D(0, 0);
  const Eigen::Index n = sys.states();
  const Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(n, n) - sys.A.cast<Complex>();
  const Eigen::VectorXcd x = M.partialPivLu().solve(sys.B.cast<Complex>());
  return (sys.C.cast<Complex>() * x)(0, 0) + sys.D(0, 0);
}

StateSpace Series(const StateSpace& first, const StateSpace& second) {
  if (first.dt != second.dt) throw std::invalid_argument("Series: the systems have different sample times");
  if (first.outputs() != second.inputs()) throw std::invalid_argument("Series: the sizes do not chain");
  const Eigen::Index n1 = first.states(), n2 = second.states();
  StateSpace s;
  s.dt = first.dt;
  s.A = Eigen::MatrixXd::Zero(n1 + n2, n1 + n2);
  s.A.topLeftCorner(n1, n1) = first.A;
  s.A.bottomLeftCorner(n2, n1) = second.B * first.C;
  s.A.bottomRightCorner(n2, n2) = second.A;
  s.B.resize(n1 + n2, first.inputs());
  s.B << first.B, second.B * first.D;
  s.C.resize(second.outputs(), n1 + n2);
  s.C << second.D * first.C, second.C;
  s.D = second.D * first.D;
  s.state_names = first.state_names;
  s.state_names.insert(s.state_names.end(), second.state_names.begin(), second.state_names.end());
  s.input_names = first.input_names;
  s.output_names = second.output_names;
  return s;
}

StateSpace DiscretiseZoh(const StateSpace& sys, double dt) {
  if (sys.discrete() || !(dt > 0.0)) throw std::invalid_argument("DiscretiseZoh: a continuous system and dt > 0");
  const Eigen::Index n = sys.states(), m = sys.inputs();
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + m, n + m);
  aug.topLeftCorner(n, n) = sys.A;
  aug.topRightCorner(n, m) = sys.B;
  const Eigen::MatrixXd e = (aug * dt).exp();
  StateSpace d = sys;
  d.A = e.topLeftCorner(n, n);
  d.B = e.topRightCorner(n, m);
  d.dt = dt;
  return d;
}

Eigen::VectorXcd ClosedLoopPoles(const StateSpace& loop) {
  RequireSiso(loop, "ClosedLoopPoles");
  const double denom = 1.0 + loop.D(0, 0);
  if (denom == 0.0) throw std::invalid_argument("ClosedLoopPoles: 1 + D = 0, the loop is not well posed");
  if (loop.states() == 0) return Eigen::VectorXcd(0);
  const Eigen::MatrixXd a_cl = loop.A - loop.B * loop.C / denom;
  return a_cl.eigenvalues();
}

bool ClosedLoopStable(const StateSpace& loop) {
  RequireSiso(loop, "ClosedLoopStable");
  if (1.0 + loop.D(0, 0) == 0.0) return false;
  // A pole on the boundary to rounding (kNeutralPole) is a neutral mode the loop does not act on,
  // such as the sway drift or the undamped pitch oscillator of the hull in the heading loop.
  const Eigen::VectorXcd p = ClosedLoopPoles(loop);
  for (Eigen::Index k = 0; k < p.size(); ++k) {
    if (loop.discrete() ? std::abs(p[k]) > 1.0 + kNeutralPole
                        : p[k].real() > kNeutralPole * std::max(1.0, std::abs(p[k])))
      return false;
  }
  return true;
}

std::vector<double> UnwrappedPhase(const StateSpace& loop, const std::vector<double>& omegas) {
  std::vector<double> phase;
  phase.reserve(omegas.size());
  for (const double w : omegas) {
    const double p = std::arg(FrequencyResponse(loop, w));
    phase.push_back(phase.empty() ? p : phase.back() + WrapPi(p - phase.back()));
  }
  return phase;
}

LoopMargins ComputeMargins(const StateSpace& loop, const MarginOptions& options) {
  RequireSiso(loop, "ComputeMargins");
  LoopMargins r;
  r.closed_loop_stable = ClosedLoopStable(loop);
  const auto [lo, hi] = SearchRange(loop, options);
  const Crossings c = FindCrossings(loop, lo, hi, std::max(10, options.points_per_decade));
  r.gain_crossovers = static_cast<int>(c.gain.size());
  r.phase_crossovers = static_cast<int>(c.phase.size());
  for (const double w : c.phase) {
    const double db = -20.0 * std::log10(std::abs(FrequencyResponse(loop, w)));
    if (db > 0.0 && db < r.gain_margin_db) {
      r.gain_margin_db = db;
      r.gain_margin_freq = w;
    } else if (db <= 0.0 && db > r.lower_gain_margin_db) {
      r.lower_gain_margin_db = db;
      r.lower_gain_margin_freq = w;
    }
  }
  for (const double w : c.gain) {
    const double pm = WrapPi(std::arg(FrequencyResponse(loop, w)) + std::numbers::pi);  // (−π, π]
    const double pm_deg = pm * 180.0 / std::numbers::pi;
    if (pm_deg < r.phase_margin_deg) {
      r.phase_margin_deg = pm_deg;
      r.crossover_rad_s = w;
    }
    const double positive = pm > 0.0 ? pm : pm + 2.0 * std::numbers::pi;  // the delay that brings −1 onto L
    r.delay_margin_s = std::min(r.delay_margin_s, positive / w);
  }
  if (!r.closed_loop_stable) r.delay_margin_s = LoopMargins::kNone;  // no margin to lose: already unstable
  if (loop.discrete() && std::isfinite(r.delay_margin_s)) r.delay_margin_samples = r.delay_margin_s / loop.dt;
  return r;
}

}  // namespace swan
