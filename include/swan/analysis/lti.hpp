#pragma once
/// A small toolkit for linear time-invariant systems (analysis.md §2, math.md §12): state-space
/// models, continuous or sampled, their frequency response, series connection, zero-order-hold
/// discretisation, a pure delay of whole samples, closed-loop stability under unit negative
/// feedback and the stability margins of a single-input single-output loop.
#include <complex>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace swan {

/// x⁺ = A x + B u, y = C x + D u (x⁺ = ẋ when continuous). dt = 0: continuous; dt > 0: sampled
/// with period dt [s]. The names are for reports only (empty or one per state/input/output).
struct StateSpace {
  Eigen::MatrixXd A, B, C, D;
  double dt{0.0};
  std::vector<std::string> state_names, input_names, output_names;

  int states() const { return static_cast<int>(A.rows()); }
  int inputs() const { return static_cast<int>(B.cols()); }
  int outputs() const { return static_cast<int>(C.rows()); }
  bool discrete() const { return dt > 0.0; }
};

/// A static gain k (no states), with sample time dt.
StateSpace MakeGain(double k, double dt);

/// A pure delay of n ≥ 0 samples of period dt > 0: y_k = u_{k−n} (n states, a shift register).
StateSpace MakeDelay(int n, double dt);

/// A single-input single-output transfer function num(s)/den(s) in controllable canonical form
/// (coefficients highest power first; deg num ≤ deg den; continuous only).
StateSpace MakeTransferFunction(const std::vector<double>& num, const std::vector<double>& den);

/// The response G(jω) of a SISO system (continuous: C (jωI − A)⁻¹ B + D; sampled: z = e^{jω dt}).
std::complex<double> FrequencyResponse(const StateSpace& sys, double omega);

/// `second` after `first` (y = G_second G_first u). Both continuous or both sampled at one dt;
/// throws std::invalid_argument otherwise or when the sizes do not chain.
StateSpace Series(const StateSpace& first, const StateSpace& second);

/// Zero-order-hold discretisation with period dt > 0: exp(dt [A B; 0 0]) = [Φ Γ; 0 I].
StateSpace DiscretiseZoh(const StateSpace& sys, double dt);

/// Eigenvalues of the closed loop u = r − y around a SISO loop (A − B C / (1 + D)).
Eigen::VectorXcd ClosedLoopPoles(const StateSpace& loop);

/// Poles this close to the stability boundary (|z| − 1, or Re s relative to max(1, |s|)) count as
/// neutral, not unstable: rounding puts the neutral modes of a model on either side of it.
inline constexpr double kNeutralPole = 1e-8;
/// True when no closed-loop pole lies outside the unit circle (sampled) or right of the imaginary
/// axis (continuous) by more than kNeutralPole; false when 1 + D = 0 (the loop is not well posed).
bool ClosedLoopStable(const StateSpace& loop);

/// Stability margins of a SISO loop L under unit negative feedback (math.md §12.4).
/// An absent quantity is +infinity (no crossing found in the frequency range).
struct LoopMargins {
  static constexpr double kNone = std::numeric_limits<double>::infinity();
  double gain_margin_db{kNone};         ///< 20 log10(1/|L|) at the worst phase crossover with |L| < 1
  double gain_margin_freq{kNone};       ///< its frequency [rad/s]
  double lower_gain_margin_db{-kNone};  ///< the same for |L| > 1 (a conditionally stable loop), ≤ 0 dB; −inf: none
  double lower_gain_margin_freq{kNone};
  double phase_margin_deg{kNone};  ///< 180° + ∠L at the gain crossover with the smallest margin
  double crossover_rad_s{kNone};   ///< that gain crossover [rad/s]
  double delay_margin_s{kNone};    ///< smallest extra delay that destabilises: min over crossovers of PM/ω_c [s]; +inf
                                   ///< when the closed loop is unstable
  double delay_margin_samples{kNone};  ///< delay_margin_s / dt (sampled loops; +inf when continuous)
  int gain_crossovers{0}, phase_crossovers{0};
  bool closed_loop_stable{false};
  double crossover_hz() const { return crossover_rad_s / (2.0 * 3.14159265358979323846); }
};

/// Options of the frequency search. 0 = chosen from the loop: for a sampled loop up to the Nyquist
/// frequency π/dt and down to 1e−6 of it; for a continuous one four decades either side of its
/// slowest and fastest non-zero poles.
struct MarginOptions {
  double omega_min{0.0};
  double omega_max{0.0};
  int points_per_decade{400};
};

/// The margins of `loop` (SISO): crossings found on a log-spaced grid, each refined by bisection
/// to rounding; with several crossings the worst is reported (math.md §12.4).
LoopMargins ComputeMargins(const StateSpace& loop, const MarginOptions& options = {});

/// The phase of L(jω) on a grid, unwrapped (successive differences kept within ±π) [rad].
std::vector<double> UnwrappedPhase(const StateSpace& loop, const std::vector<double>& omegas);

}  // namespace swan
