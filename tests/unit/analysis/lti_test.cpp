// The LTI toolkit against closed forms: margins of K/(s(s+1)), K/(s(s+1)(s+2)) and of a sampled
// integrator, an unstable gain flagged, ZOH of a first-order lag, delays, series, unwrapped phase.
#include "swan/analysis/lti.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace swan {
namespace {

constexpr double kPi = std::numbers::pi;
double Deg(double rad) { return rad * 180.0 / kPi; }

TEST(Margins, TypeOneSecondOrderLoopMatchesTheClosedForm) {
  // L = K / (s (s + 1)): |L| = 1 at ω_c² = (√(1 + 4K²) − 1)/2, PM = 90° − atan ω_c, no phase crossover.
  const double k = 2.0;
  const LoopMargins m = ComputeMargins(MakeTransferFunction({k}, {1.0, 1.0, 0.0}));
  const double wc = std::sqrt((std::sqrt(1.0 + 4.0 * k * k) - 1.0) / 2.0);
  EXPECT_TRUE(m.closed_loop_stable);
  EXPECT_NEAR(m.crossover_rad_s, wc, 1e-9 * wc);
  EXPECT_NEAR(m.phase_margin_deg, 90.0 - Deg(std::atan(wc)), 1e-7);
  EXPECT_NEAR(m.delay_margin_s, (kPi / 2.0 - std::atan(wc)) / wc, 1e-9);
  EXPECT_FALSE(std::isfinite(m.gain_margin_db));
  EXPECT_FALSE(std::isfinite(m.delay_margin_samples));  // continuous: no samples
  EXPECT_NEAR(m.crossover_hz(), wc / (2.0 * kPi), 1e-9);
}

TEST(Margins, ThirdOrderLoopHasTheGainMarginOfItsPhaseCrossover) {
  // L = K / (s (s + 1)(s + 2)): ∠L = −180° at ω = √2 where |L| = K/6, so GM = 6/K.
  const double k = 2.0;
  const LoopMargins m = ComputeMargins(MakeTransferFunction({k}, {1.0, 3.0, 2.0, 0.0}));
  EXPECT_TRUE(m.closed_loop_stable);
  EXPECT_NEAR(m.gain_margin_db, 20.0 * std::log10(6.0 / k), 1e-8);
  EXPECT_NEAR(m.gain_margin_freq, std::sqrt(2.0), 1e-9);
  EXPECT_EQ(m.phase_crossovers, 1);
  EXPECT_FALSE(std::isfinite(m.lower_gain_margin_db));
}

TEST(Margins, AnUnstableGainIsFlaggedAndItsCrossoverNamedAsLowerMargin) {
  // K = 10 > 6: the closed loop s³ + 3s² + 2s + 10 has roots right of the axis.
  const LoopMargins m = ComputeMargins(MakeTransferFunction({10.0}, {1.0, 3.0, 2.0, 0.0}));
  EXPECT_FALSE(m.closed_loop_stable);
  EXPECT_FALSE(std::isfinite(m.gain_margin_db));
  EXPECT_NEAR(m.lower_gain_margin_db, 20.0 * std::log10(6.0 / 10.0), 1e-8);
  EXPECT_LT(m.phase_margin_deg, 0.0);
  EXPECT_FALSE(std::isfinite(m.delay_margin_s));  // nothing left to lose
}

TEST(Margins, SampledIntegratorMatchesTheClosedFormUpToNyquist) {
  // L(z) = K T / (z − 1): at z = −1 (Nyquist) L = −K T/2, GM = 2/(K T); |L| = 1 at ω T = 2 asin(K T/2),
  // where ∠L = −90° − ω T/2, PM = 90° − ω T/2; closed-loop pole 1 − K T.
  const double t = 1e-3, kt = 0.5;
  StateSpace l = MakeGain(0.0, t);
  l.A = Eigen::MatrixXd::Ones(1, 1);
  l.B = Eigen::MatrixXd::Constant(1, 1, kt);
  l.C = Eigen::MatrixXd::Ones(1, 1);
  const LoopMargins m = ComputeMargins(l);
  const double theta = 2.0 * std::asin(kt / 2.0);
  EXPECT_TRUE(m.closed_loop_stable);
  EXPECT_NEAR(m.gain_margin_db, 20.0 * std::log10(2.0 / kt), 1e-9);
  EXPECT_NEAR(m.gain_margin_freq, kPi / t, 1e-6);
  EXPECT_NEAR(m.crossover_rad_s, theta / t, 1e-6);
  EXPECT_NEAR(m.phase_margin_deg, 90.0 - Deg(theta / 2.0), 1e-7);
  EXPECT_NEAR(m.delay_margin_samples, (kPi / 2.0 - theta / 2.0) / theta, 1e-7);
  l.B(0, 0) = 2.5;  // K T > 2: pole 1 − K T outside the unit circle
  EXPECT_FALSE(ComputeMargins(l).closed_loop_stable);
}

TEST(Lti, ZeroOrderHoldOfAFirstOrderLagIsExact) {
  const double a = 30.0, t = 0.01;
  const StateSpace d = DiscretiseZoh(MakeTransferFunction({a}, {1.0, a}), t);
  ASSERT_EQ(d.states(), 1);
  EXPECT_NEAR(d.A(0, 0), std::exp(-a * t), 1e-14);
  EXPECT_NEAR(d.C(0, 0) * d.B(0, 0), 1.0 - std::exp(-a * t), 1e-14);
  // Its response is the z-transform (1 − e^{−aT}) / (z − e^{−aT}).
  const double w = 40.0;
  const std::complex<double> z = std::exp(std::complex<double>(0.0, w * t));
  EXPECT_LT(std::abs(FrequencyResponse(d, w) - (1.0 - std::exp(-a * t)) / (z - std::exp(-a * t))), 1e-14);
}

TEST(Lti, DelaySeriesAndUnwrappedPhase) {
  const double t = 2e-3, w = 300.0;
  const StateSpace delay = MakeDelay(3, t);
  EXPECT_LT(std::abs(FrequencyResponse(delay, w) - std::exp(std::complex<double>(0.0, -3.0 * w * t))), 1e-14);
  EXPECT_EQ(std::abs(FrequencyResponse(MakeDelay(0, t), w)), 1.0);
  const StateSpace lag = DiscretiseZoh(MakeTransferFunction({50.0}, {1.0, 50.0}), t);
  const std::complex<double> product = FrequencyResponse(lag, w) * FrequencyResponse(delay, w);
  EXPECT_LT(std::abs(FrequencyResponse(Series(delay, lag), w) - product), 1e-14);
  EXPECT_THROW(Series(delay, MakeTransferFunction({1.0}, {1.0, 1.0})), std::invalid_argument);
  // 1/(s + 1)^4 winds through −360°: the unwrapped phase follows it, the principal value does not.
  const StateSpace four = MakeTransferFunction({1.0}, {1.0, 4.0, 6.0, 4.0, 1.0});
  std::vector<double> ws;
  for (int k = 0; k <= 400; ++k) ws.push_back(std::pow(10.0, -2.0 + k * 0.01));
  const std::vector<double> phase = UnwrappedPhase(four, ws);
  EXPECT_NEAR(Deg(phase.back()), -4.0 * Deg(std::atan(100.0)), 1e-8);
  EXPECT_GT(std::abs(Deg(std::arg(FrequencyResponse(four, 100.0))) - Deg(phase.back())), 300.0);
}

}  // namespace
}  // namespace swan
