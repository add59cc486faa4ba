// The attitude loops around the linearised vehicle against docs/guidance.md §2.2–§2.3
// (docs/linearization.md §5, §6).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>

#include "analysis_test_util.hpp"
#include "swan/analysis/attitude_loops.hpp"

namespace swan {
namespace {

using Complex = std::complex<double>;

LinearModel Cruise() { return test::LevelLinearModel(test::DefaultPlant(), 1.0); }

bool HasRoot(const std::vector<Complex>& roots, Complex want, double tol) {
  return std::any_of(roots.begin(), roots.end(), [&](Complex r) { return std::abs(r - want) < tol; });
}

double MaxReal(const std::vector<Complex>& roots) {
  double m = -1e300;
  for (Complex r : roots) m = std::max(m, r.real());
  return m;
}

void ExpectPolynomial(const std::vector<double>& monic, const std::vector<double>& doc) {
  ASSERT_EQ(monic.size(), doc.size());
  for (std::size_t i = 0; i < doc.size(); ++i) {
    const double scaled = monic[i] * doc[0];  // the doc's polynomial is J times the monic one
    EXPECT_NEAR(scaled, doc[i], 0.02 * std::abs(doc[i])) << "coefficient of s^" << (doc.size() - 1 - i);
  }
}

TEST(AttitudeLoops, PaperGainsGiveTheRouthPolynomialOfGuidance22) {
  const LinearModel lin = Cruise();
  const AttitudeParams paper = AttitudeParams::Paper();
  const LinearModel yaw = AxisChannel(lin, AttitudeAxis::kHeading);
  const std::vector<double> p = ContinuousCharacteristic(yaw, AttitudeAxis::kHeading, paper.heading);
  ExpectPolynomial(p, {14.8, 3.0, 9.0, 150.0});
  EXPECT_TRUE(HasRoot(PolynomialRoots(p), {0.967, 1.951}, 0.005));
  EXPECT_TRUE(HasRoot(PolynomialRoots(p), {0.967, -1.951}, 0.005));
  const LinearModel pitch = AxisChannel(lin, AttitudeAxis::kPitch);
  const std::vector<double> q = ContinuousCharacteristic(pitch, AttitudeAxis::kPitch, paper.pitch);
  ExpectPolynomial(q, {14.8, 3.0, 24.7, 150.0});
  EXPECT_TRUE(HasRoot(PolynomialRoots(q), {0.883, 2.090}, 0.005));
}

TEST(AttitudeLoops, DefaultGainsPlaceThePolesOfGuidance23) {
  // (s + 0.5)(s² + 1.6 s + 1): −0.5 and −0.8 ± 0.6j, up to the rounding of the gains.
  const LinearModel yaw = AxisChannel(Cruise(), AttitudeAxis::kHeading);
  const std::vector<Complex> r =
      PolynomialRoots(ContinuousCharacteristic(yaw, AttitudeAxis::kHeading, AttitudeParams{}.heading));
  EXPECT_TRUE(HasRoot(r, {-0.5, 0.0}, 0.02));
  EXPECT_TRUE(HasRoot(r, {-0.8, 0.6}, 0.03));
}

TEST(AttitudeLoops, FilteredServoedAndSampledLoopsKeepTheVerdicts) {
  const LinearModel lin = Cruise();
  for (AttitudeAxis axis : {AttitudeAxis::kHeading, AttitudeAxis::kPitch}) {
    const AttitudeParams paper = AttitudeParams::Paper(), tuned;
    const AttitudeBlockParams& gp = axis == AttitudeAxis::kHeading ? paper.heading : paper.pitch;
    const AttitudeBlockParams& gt = axis == AttitudeAxis::kHeading ? tuned.heading : tuned.pitch;
    // The full 11-state vehicle with the loop closed: the continuous form and the sampled one.
    const LinearModel cp = ContinuousAttitudeLoop(lin, axis, gp, 0.03);
    const LinearModel ct = ContinuousAttitudeLoop(lin, axis, gt, 0.03);
    const LinearModel dp = DiscreteAttitudeLoop(lin, axis, gp, {});
    const LinearModel dt = DiscreteAttitudeLoop(lin, axis, gt, {});
    EXPECT_GT(MaxReal(Poles(cp)), 0.5);
    EXPECT_GT(MaxReal(Poles(dp)), 0.5);
    // The tuned loop: every pole of the loop's own channel in the left half-plane. Poles on the
    // imaginary axis belong to the open channels (the other angle, depth).
    for (const LinearModel* m : {&ct, &dt}) EXPECT_LT(MaxReal(Poles(*m)), 1e-6);
    // The paper's unstable pair moves little from the Routh roots when filter, servo and sampling
    // are added (reported in docs/linearization.md §5).
    const Complex routh = axis == AttitudeAxis::kHeading ? Complex(0.967, 1.951) : Complex(0.883, 2.090);
    EXPECT_TRUE(HasRoot(Poles(dp), routh, 0.15));
  }
}

// Phase margin from L(jω) by a crossover search of this test's own (docs/guidance.md §2.3 table:
// about 59° at 25 N with a 30 ms servo lag, the 30 ms filter and a 15 ms delay).
TEST(AttitudeLoops, OpenLoopPhaseMarginMatchesTheTableOfGuidance23) {
  const auto L = OpenLoopResponse(Cruise(), AttitudeAxis::kHeading, AttitudeParams{}.heading, {});
  double lo = 0.1, hi = 20.0;  // |L| falls through 1 once in this band
  ASSERT_GT(std::abs(L(lo)), 1.0);
  ASSERT_LT(std::abs(L(hi)), 1.0);
  for (int i = 0; i < 100; ++i) {
    const double mid = std::sqrt(lo * hi);
    (std::abs(L(mid)) > 1.0 ? lo : hi) = mid;
  }
  const double pm = 180.0 + std::arg(L(lo)) * 180.0 / M_PI;
  std::printf("default gains at 25 N: phase margin %.2f deg at %.3f rad/s\n", pm, lo);
  EXPECT_NEAR(pm, 59.0, 2.0) << "crossover " << lo << " rad/s";
}

}  // namespace
}  // namespace swan
