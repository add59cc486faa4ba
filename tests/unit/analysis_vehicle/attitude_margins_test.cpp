// The attitude loops broken at the deflection command (docs/analysis.md §8): closed again by the
// LTI toolkit they have the poles of the closed loop assembled directly; their phase margin agrees
// with the continuous loop with a pure delay; the paper's gains are flagged, the defaults are not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include "analysis_test_util.hpp"
#include "swan/analysis/attitude_loops.hpp"
#include "swan/analysis/attitude_margins.hpp"
#include "swan/analysis/servo_loop.hpp"
#include "swan/sim/scenario.hpp"

namespace swan {
namespace {

using Complex = std::complex<double>;

ScenarioParams DefaultParams() {
  ScenarioParams p;
  p.name = "attitude_margins_test";
  return p;
}

/// Every pole of `want` has a partner in `got` within tol (same count).
void ExpectSamePoles(const Eigen::VectorXcd& got, const std::vector<Complex>& want_s, double dt, double tol) {
  ASSERT_EQ(static_cast<std::size_t>(got.size()), want_s.size());
  for (const Complex s : want_s) {
    const Complex z = std::exp(s * dt);
    double best = 1e300;
    for (Eigen::Index k = 0; k < got.size(); ++k) best = std::min(best, std::abs(got[k] - z));
    EXPECT_LT(best, tol) << "pole s = " << s;
  }
}

TEST(AttitudeMargins, TheOpenLoopClosedByTheToolkitHasThePolesOfTheAssembledClosedLoop) {
  const LinearModel lin = test::LevelLinearModel(test::DefaultPlant(), 1.0);
  for (const AttitudeParams& a : {AttitudeParams{}, AttitudeParams::Paper()}) {
    for (const AttitudeAxis axis : {AttitudeAxis::kHeading, AttitudeAxis::kPitch}) {
      for (const bool delay : {false, true}) {
        const AttitudeBlockParams g = axis == AttitudeAxis::kHeading ? a.heading : a.pitch;
        const LoopTiming t{.sample_time = 0.01, .servo_lag = 0.03, .one_sample_delay = delay, .delay = 0.0};
        const StateSpace open = AttitudeOpenLoop(lin, axis, g, t);
        // 1e-7 in z: the hull's repeated poles at z = 1 (heading, depth, sway and heave with no
        // linear damping) are defective, and their eigenvalues are then known to about sqrt(ε).
        ExpectSamePoles(ClosedLoopPoles(open), Poles(DiscreteAttitudeLoop(lin, axis, g, t)), t.sample_time, 1e-7);
      }
    }
  }
}

TEST(AttitudeMargins, WithTheServoLoopTheOpenLoopStillHasThePolesOfTheAssembledClosedLoop) {
  // The servo as the drive servo's closed loop lifted over the vehicle period (math.md §12.5).
  const ScenarioModel model = ScenarioModel::Build(DefaultParams());
  const LinearModel lin = test::LevelLinearModel(model.plant, 1.0);
  for (const AttitudeAxis axis : {AttitudeAxis::kHeading, AttitudeAxis::kPitch}) {
    for (const bool delay : {false, true}) {
      const AttitudeParams a;
      const AttitudeBlockParams g = axis == AttitudeAxis::kHeading ? a.heading : a.pitch;
      const LoopTiming t{.sample_time = 0.01,
                         .servo_model = ServoModel::kLinearisedLoop,
                         .servo_loop = ScenarioServoClosedLoop(model),
                         .one_sample_delay = delay,
                         .delay = 0.0};
      const StateSpace open = AttitudeOpenLoop(lin, axis, g, t);
      // 1e-5 in z: the lifted servo states are badly scaled against the hull's (the PID's 1/T_s =
      // 10³ and the voltage gains of 10³–10⁴), so its eigenvalues are known to a few 10⁻⁶ (the
      // vehicle's poles still agree to 10⁻⁷). The closed loops are the same map, built two ways.
      ExpectSamePoles(ClosedLoopPoles(open), Poles(DiscreteAttitudeLoop(lin, axis, g, t)), t.sample_time, 1e-5);
      const LoopMargins m = ComputeMargins(open);
      std::printf("servo-loop model, %s, delay %d: PM %.1f deg at %.3f rad/s, GM %.1f dB\n",
                  axis == AttitudeAxis::kHeading ? "heading" : "pitch", delay ? 1 : 0, m.phase_margin_deg,
                  m.crossover_rad_s, m.gain_margin_db);
      EXPECT_TRUE(m.closed_loop_stable);
    }
  }
}

TEST(AttitudeMargins, TheGainAndDelayMarginsAreWhereTheClosedLoopPolesLeaveTheUnitCircle) {
  // Two algorithms: the frequency sweep's margins against the eigenvalues of the loop closed with
  // the gain raised, or the delay lengthened, to just short of and just past them.
  const LinearModel lin = test::LevelLinearModel(test::DefaultPlant(), 1.0);
  for (const AttitudeAxis axis : {AttitudeAxis::kHeading, AttitudeAxis::kPitch}) {
    const AttitudeParams a;
    const StateSpace open = AttitudeOpenLoop(lin, axis, axis == AttitudeAxis::kHeading ? a.heading : a.pitch,
                                             {.sample_time = 0.01, .servo_lag = 0.03, .one_sample_delay = true});
    const LoopMargins m = ComputeMargins(open);
    ASSERT_TRUE(m.closed_loop_stable);
    ASSERT_TRUE(std::isfinite(m.gain_margin_db));
    const double k = std::pow(10.0, m.gain_margin_db / 20.0);
    EXPECT_TRUE(ClosedLoopStable(Series(open, MakeGain(0.99 * k, open.dt))));
    EXPECT_FALSE(ClosedLoopStable(Series(open, MakeGain(1.01 * k, open.dt))));
    // The delay margin in whole samples: the loop survives the samples below it, not the next one.
    const int n = static_cast<int>(std::floor(m.delay_margin_samples));
    ASSERT_GT(n, 2);
    EXPECT_TRUE(ClosedLoopStable(Series(open, MakeDelay(n, open.dt))));
    EXPECT_FALSE(ClosedLoopStable(Series(open, MakeDelay(n + 1, open.dt))));
  }
}

TEST(AttitudeMargins, TheSampledDerivativeIsWeakerThanTheContinuousBlock) {
  // AttitudeBlock's discrete derivative d (z − 1)/(z − a_f), d = K_y T1 a_f / T_f, has the low-frequency
  // gain K_y T1 a_f dt / (T_f (1 − a_f)): 0.8425 K_y T1 at dt = 10 ms, T_f = 30 ms (docs/analysis.md §8).
  // So the sampled loop crosses over lower than the continuous L(jω) with the nominal T1 does.
  const LinearModel lin = test::LevelLinearModel(test::DefaultPlant(), 1.0);
  const AttitudeBlockParams g = AttitudeParams{}.heading;
  const double af = std::exp(-0.01 / g.t_f);
  EXPECT_NEAR(af * 0.01 / (g.t_f * (1.0 - af)), 0.8425, 1e-4);
  AttitudeBlockParams matched = g;
  matched.t1 *= af * 0.01 / (g.t_f * (1.0 - af));
  const LoopMargins sampled = ComputeMargins(AttitudeOpenLoop(
      lin, AttitudeAxis::kHeading, g, {.sample_time = 0.01, .servo_lag = 0.03, .one_sample_delay = true}));
  // The continuous loop with the matched derivative and the 15 ms of delay the sampling adds.
  const auto L = OpenLoopResponse(lin, AttitudeAxis::kHeading, matched,
                                  {.sample_time = 0.01, .servo_lag = 0.03, .one_sample_delay = true, .delay = 0.015});
  double lo = sampled.crossover_rad_s / 3.0, hi = sampled.crossover_rad_s * 3.0;
  ASSERT_GT(std::abs(L(lo)), 1.0);
  ASSERT_LT(std::abs(L(hi)), 1.0);
  for (int i = 0; i < 100; ++i) {
    const double mid = std::sqrt(lo * hi);
    (std::abs(L(mid)) > 1.0 ? lo : hi) = mid;
  }
  EXPECT_NEAR(sampled.crossover_rad_s, lo, 0.03 * lo);
  EXPECT_NEAR(sampled.phase_margin_deg, 180.0 + std::arg(L(lo)) * 180.0 / M_PI, 2.0);
}

TEST(AttitudeMargins, ThePaperGainsAreFlaggedAndTheDefaultsAreStableAtEverySpeed) {
  const std::vector<double> speeds{0.3, 1.0, 2.0};
  for (const bool paper : {false, true}) {
    ScenarioParams p = DefaultParams();
    if (paper) p.controller.attitude = AttitudeParams::Paper();
    const AttitudeReports r = AttitudeLoopReports(ScenarioModel::Build(p), speeds);
    EXPECT_TRUE(r.refused.empty());
    ASSERT_EQ(r.loops.size(), 2 * 2 * speeds.size());
    for (const LoopReport& loop : r.loops) {
      EXPECT_EQ(loop.margins.closed_loop_stable, !paper) << loop.name;
      if (!paper) {
        // The targets for the gain and delay margins; the phase margin is not met at
        // 0.3 m/s (docs/analysis.md §8), so it is not asserted here.
        EXPECT_GT(loop.margins.gain_margin_db, 6.0) << loop.name;
        EXPECT_GT(loop.margins.delay_margin_samples, 2.0) << loop.name;
      }
    }
  }
}

TEST(AttitudeMargins, ASpeedWithoutALevelTrimIsRefusedWithItsReason) {
  // Beyond the propeller's speed limit no level trim exists.
  const AttitudeReports r = AttitudeLoopReports(ScenarioModel::Build(DefaultParams()), {1.0, 40.0});
  EXPECT_EQ(r.loops.size(), 4u);
  ASSERT_EQ(r.refused.size(), 1u);
  EXPECT_NE(r.refused[0].find("40 m/s"), std::string::npos) << r.refused[0];
}

TEST(AttitudeMargins, TheScheduleFactorIsTheControllers) {
  AttitudeParams a;
  EXPECT_DOUBLE_EQ(AttitudeScheduleFactor(a, 25.0), 1.0);
  EXPECT_DOUBLE_EQ(AttitudeScheduleFactor(a, 12.5), 2.0);
  EXPECT_DOUBLE_EQ(AttitudeScheduleFactor(a, 1.0), a.schedule_max);
  EXPECT_DOUBLE_EQ(AttitudeScheduleFactor(a, 100.0), 1.0);
  a.schedule_thrust = 0.0;
  EXPECT_DOUBLE_EQ(AttitudeScheduleFactor(a, 1.0), 1.0);
}

}  // namespace
}  // namespace swan

namespace swan {
namespace {

// `swan margins --wrist servo-loop` (docs/analysis.md §8.2): every attitude loop of the report is
// built with the drive servo's closed loop, its gain and delay margins are where the loop closed
// with the gain raised or the delay lengthened loses stability, and the wrist model changes the
// margins against the 30 ms lag's.
TEST(AttitudeMargins, TheServoLoopWristOfTheReportHoldsItsMarginsWhenClosed) {
  const ScenarioModel model = ScenarioModel::Build(DefaultParams());
  const AttitudeReports lag = AttitudeLoopReports(model, {1.0, 2.0});
  const AttitudeReports servo = AttitudeLoopReports(model, {1.0, 2.0}, ServoModel::kLinearisedLoop);
  ASSERT_EQ(servo.loops.size(), lag.loops.size());
  for (std::size_t i = 0; i < servo.loops.size(); ++i) {
    const LoopReport& r = servo.loops[i];
    SCOPED_TRACE(r.name);
    EXPECT_EQ(r.name, lag.loops[i].name);
    EXPECT_NE(r.construction.find("servo's linearised closed loop"), std::string::npos) << r.construction;
    // More states than the lag's single one: the servo loop's states are in the loop.
    EXPECT_GT(r.loop.states(), lag.loops[i].loop.states() + 2);
    const LoopMargins& m = r.margins;
    ASSERT_TRUE(m.closed_loop_stable);
    EXPECT_GT(std::abs(m.phase_margin_deg - lag.loops[i].margins.phase_margin_deg), 0.5);
    const double k = std::pow(10.0, m.gain_margin_db / 20.0);
    EXPECT_TRUE(ClosedLoopStable(Series(r.loop, MakeGain(0.99 * k, r.loop.dt))));
    EXPECT_FALSE(ClosedLoopStable(Series(r.loop, MakeGain(1.01 * k, r.loop.dt))));
    const int n = static_cast<int>(std::floor(m.delay_margin_samples));
    EXPECT_TRUE(ClosedLoopStable(Series(r.loop, MakeDelay(n, r.loop.dt))));
    EXPECT_FALSE(ClosedLoopStable(Series(r.loop, MakeDelay(n + 1, r.loop.dt))));
  }
}

}  // namespace
}  // namespace swan
