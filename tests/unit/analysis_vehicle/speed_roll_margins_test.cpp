// The speed loop and the roll/duct loop broken at their actuator commands (docs/analysis.md §8.1,
// math.md §12.7): the toolkit's continuous loops, closed, have the roots of the characteristic
// polynomials derived by hand from the parameters; the gain and delay margins of the sampled loops
// are where the closed-loop poles leave the unit circle; the reports of a scenario.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "analysis_test_util.hpp"
#include "swan/analysis/attitude_loops.hpp"
#include "swan/analysis/speed_roll_loops.hpp"
#include "swan/sim/scenario.hpp"

namespace swan {
namespace {

using Complex = std::complex<double>;

/// The polynomial product of a and b (coefficients highest power first).
std::vector<double> Mul(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> c(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) c[i + j] += a[i] * b[j];
  return c;
}
/// a + b, aligned at the constant term.
std::vector<double> Add(std::vector<double> a, std::vector<double> b) {
  if (a.size() < b.size()) std::swap(a, b);
  const std::size_t off = a.size() - b.size();
  for (std::size_t j = 0; j < b.size(); ++j) a[off + j] += b[j];
  return a;
}

/// Every root of `hand` has a pole of the closed toolkit loop within rel·max(1, |s|).
void ExpectRootsAmongPoles(const std::vector<double>& hand, const Eigen::VectorXcd& poles, double rel) {
  double worst = 0.0;
  for (const Complex s : PolynomialRoots(hand)) {
    double best = 1e300;
    for (Eigen::Index k = 0; k < poles.size(); ++k) best = std::min(best, std::abs(poles[k] - s));
    EXPECT_LT(best, rel * std::max(1.0, std::abs(s))) << "hand root s = " << s;
    worst = std::max(worst, best / std::max(1.0, std::abs(s)));
    std::printf("  hand root %.6g%+.6gj\n", s.real(), s.imag());
  }
  std::printf("  worst distance to a toolkit pole, relative: %.3g\n", worst);
}

struct Level {
  PlantModel plant = test::DefaultPlant();
  TrimResult trim;
  LinearModel vehicle;
  explicit Level(double speed) {
    trim = FindTrim(plant, {.speed = speed, .climb = 0.0});
    vehicle = LinearizeVehicle(plant, trim.x, trim.u);
  }
};

TEST(SpeedRollMargins, TheContinuousSpeedLoopHasTheRootsOfTheHandSurgePolynomial) {
  // (m + X_u̇) u̇ = T − 2 d2x U δu, τ_n ṅ = n* − n, T = ρD⁴K_T n² (cos ε along x), n* = T*/(2 sqrt(ĉ T0)),
  // T* = −(K_p + K_i/s) u:  (τ_n s + 1) s (M s + 2 d2x U) + g (K_p s + K_i) = 0, g = dT/dT*.
  for (const double speed : {0.3, 1.0, 2.0}) {
    const Level lv(speed);
    ASSERT_TRUE(lv.trim.ok);
    const HullParams& h = lv.plant.hull();
    const SpeedParams k;
    const VehicleModelParams est;
    const double c_plant =
        lv.plant.environment().water_density * std::pow(lv.plant.propeller().diameter, 4) * lv.plant.propeller().k_t;
    const double c_est = est.water_density * std::pow(est.prop_diameter, 4) * est.prop_kt;
    const double g =
        2.0 * c_plant * lv.trim.prop_speed * std::cos(lv.trim.u[kUDeltaD]) / (2.0 * std::sqrt(c_est * lv.trim.thrust));
    const double mass = h.mass + h.added_mass.x(), tau_n = lv.plant.propeller().time_constant;
    const std::vector<double> hand =
        Add(Mul(Mul({tau_n, 1.0}, {1.0, 0.0}), {mass, 2.0 * h.d2x * speed}), {g * k.kp, g * k.ki});
    const StateSpace open = SpeedOpenLoop(lv.vehicle, k, est, lv.trim.thrust, 0.0, false);
    ExpectRootsAmongPoles(hand, ClosedLoopPoles(open), 1e-6);
  }
}

TEST(SpeedRollMargins, TheContinuousRollLoopHasTheRootsOfTheHandRollPolynomial) {
  // J ϑ̈ + c ϑ̇ + k ϑ = cos ε τ_t, τ_t = −(k_s + I_a s) s_d, (τ s + 1) s_d = σ̇* − ϑ̇, σ̇* = −M*/(cos ε k̂_s),
  // M* = −(k_ϑ + k_p s + k_i/s) ϑ. Times k̂_s s (τ s + 1):
  // k̂_s s (τs+1)(Js² + cs + k) + (k_s + I_a s)(k_p s² + k_ϑ s + k_i − k̂_s cos ε s²) = 0.
  for (const double speed : {0.3, 1.0, 2.0}) {
    const Level lv(speed);
    ASSERT_TRUE(lv.trim.ok);
    const HullParams& h = lv.plant.hull();
    const DuctParams& duct = lv.plant.duct();
    const ControllerModelParams est;
    const TorqueBalanceParams k;
    const double rho_d5_kq =
        lv.plant.environment().water_density * std::pow(lv.plant.propeller().diameter, 5) * lv.plant.propeller().k_q;
    const double sigma0 = std::sqrt(rho_d5_kq / duct.k_d) * lv.trim.prop_speed;
    const double k_s = 2.0 * duct.k_d * sigma0, k_hat = 2.0 * est.duct_drag * sigma0;
    const double cos_e = std::cos(lv.trim.u[kUDeltaD]), tau = kDuctServoLag;
    const double j = h.inertia.x() + h.added_inertia.x(), c = h.roll_damping_linear;
    const double restoring =
        h.buoyancy_ratio * h.mass * lv.plant.environment().gravity * h.metacentric_height * std::cos(lv.trim.pitch);
    const std::vector<double> hull = Mul(Mul({k_hat, 0.0}, {tau, 1.0}), {j, c, restoring});
    const std::vector<double> duct_part =
        Mul({duct.inertia_axial, k_s}, {k.k_roll_rate - k_hat * cos_e, k.k_roll, k.k_roll_int});
    const DuctPath path = RollDuctPath(lv.plant, est, lv.trim.prop_speed, std::abs(lv.trim.u[kUDeltaD]), tau);
    EXPECT_NEAR(path.drag_slope, k_s, 1e-9 * k_s);
    const StateSpace open = RollOpenLoop(lv.vehicle, path, k, 0.0, false);
    ExpectRootsAmongPoles(Add(hull, duct_part), ClosedLoopPoles(open), 1e-6);
  }
}

TEST(SpeedRollMargins, HoldingTheDuctInTheRollFreeFrameDestabilisesTheOpenRollChannelAtSpeed) {
  // The joint reference σ − ϑ turns the duct against the hull's roll rate, and the drag on the
  // relative rate returns +2 K_d |σ̇0| p: the roll oscillator's damping k1 − 2 K_d |σ̇0| cos ε turns
  // negative once |σ̇0| > k1/(2 K_d) = 5 rad/s (n ≈ 16 rev/s, between 1 and 2 m/s).
  for (const double speed : {1.0, 2.0}) {
    const Level lv(speed);
    const DuctPath path = RollDuctPath(lv.plant, ControllerModelParams{}, lv.trim.prop_speed, 0.0, kDuctServoLag);
    // The roll pair: the complex poles whose eigenvector lies mostly in (p, ϑ, s), s following −p. The pitch
    // oscillator (1.03 rad/s, undamped without cross-flow at trim) must not be taken for it.
    const Eigen::EigenSolver<Eigen::MatrixXd> eig(RollPlant(lv.vehicle, path).A);
    double oscillator = -1e300, share = 0.0;
    for (Eigen::Index k = 0; k < eig.eigenvalues().size(); ++k) {
      const Eigen::VectorXcd v = eig.eigenvectors().col(k);
      const double roll_share =
          std::hypot(std::abs(v[kXp]), std::abs(v[kXRoll]), std::abs(v[kVehicleStates])) / v.norm();
      if (std::abs(eig.eigenvalues()[k].imag()) > 1e-6 && roll_share > share) {
        share = roll_share;
        oscillator = eig.eigenvalues()[k].real();
      }
    }
    ASSERT_GT(share, 0.9);
    const double net_damping = lv.plant.hull().roll_damping_linear - path.drag_slope;
    std::printf("  U = %g m/s: net damping %.4g N m s, roll pair Re %.4g 1/s (share %.3f)\n", speed, net_damping,
                oscillator, share);
    EXPECT_EQ(oscillator > 0.0, net_damping < 0.0) << speed;
    EXPECT_EQ(speed > 1.5, net_damping < 0.0) << speed;
  }
}

TEST(SpeedRollMargins, TheRollDelayMarginIsThatOfTheCrossoverAboveTheRollResonance) {
  // |L| crosses 1 twice: below the roll oscillator sqrt(B Y_c/J) ≈ 2.7 rad/s with the phase leading
  // (the reported, signed phase margin near −150°, math.md §12.4), and above it with a phase lag.
  // The delay margin must be the second crossover's (180° + ∠L)/ω, found here by bisection.
  for (const double speed : {0.3, 1.0, 2.0}) {
    const Level lv(speed);
    const DuctPath path = RollDuctPath(lv.plant, ControllerModelParams{}, lv.trim.prop_speed,
                                       std::abs(lv.trim.u[kUDeltaD]), kDuctServoLag);
    const StateSpace open = RollOpenLoop(lv.vehicle, path, TorqueBalanceParams{}, 0.01, true);
    const LoopMargins m = ComputeMargins(open);
    const auto gain = [&](double w) { return std::abs(FrequencyResponse(open, w)); };
    double lo = 2.8, hi = 50.0;
    ASSERT_GT(gain(lo), 1.0);
    ASSERT_LT(gain(hi), 1.0);
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (gain(mid) > 1.0 ? lo : hi) = mid;
    }
    const double pm = M_PI + std::arg(FrequencyResponse(open, lo));  // rad, in (0, π) here
    std::printf(
        "  U = %g m/s: lower crossover %.4g rad/s (PM %.2f deg); upper %.4g rad/s, PM %.2f deg, "
        "delay margin %.4g s\n",
        speed, m.crossover_rad_s, m.phase_margin_deg, lo, pm * 180.0 / M_PI, pm / lo);
    EXPECT_LT(m.crossover_rad_s, 2.0);
    EXPECT_LT(m.phase_margin_deg, -90.0);
    EXPECT_NEAR(m.delay_margin_s, pm / lo, 1e-6);
  }
}

TEST(SpeedRollMargins, TheGainAndDelayMarginsAreWhereTheClosedLoopPolesLeaveTheUnitCircle) {
  const Level lv(1.0);
  const DuctPath path = RollDuctPath(lv.plant, ControllerModelParams{}, lv.trim.prop_speed, 0.0, kDuctServoLag);
  for (const bool delay : {false, true}) {
    const StateSpace speed =
        SpeedOpenLoop(lv.vehicle, SpeedParams{}, VehicleModelParams{}, lv.trim.thrust, 0.01, delay);
    const StateSpace roll = RollOpenLoop(lv.vehicle, path, TorqueBalanceParams{}, 0.01, delay);
    for (const StateSpace& open : {speed, roll}) {
      const LoopMargins m = ComputeMargins(open);
      ASSERT_TRUE(m.closed_loop_stable);
      ASSERT_TRUE(std::isfinite(m.gain_margin_db));
      const double g = std::pow(10.0, m.gain_margin_db / 20.0);
      EXPECT_TRUE(ClosedLoopStable(Series(open, MakeGain(0.99 * g, open.dt))));
      EXPECT_FALSE(ClosedLoopStable(Series(open, MakeGain(1.01 * g, open.dt))));
      const int n = static_cast<int>(std::floor(m.delay_margin_samples));
      ASSERT_GE(n, 1);
      EXPECT_TRUE(ClosedLoopStable(Series(open, MakeDelay(n, open.dt))));
      EXPECT_FALSE(ClosedLoopStable(Series(open, MakeDelay(n + 1, open.dt))));
    }
  }
}

TEST(SpeedRollMargins, TheSampledLoopsApproachTheContinuousOnesAsTheSampleTimeShrinks) {
  // The ZOH and the sampled PI/PID cost phase in proportion to dt: at 0.1 ms the phase margin is
  // the continuous one to within a fraction of a degree.
  const Level lv(1.0);
  const DuctPath path = RollDuctPath(lv.plant, ControllerModelParams{}, lv.trim.prop_speed, 0.0, kDuctServoLag);
  const auto speed = [&](double dt) {
    return ComputeMargins(SpeedOpenLoop(lv.vehicle, SpeedParams{}, VehicleModelParams{}, lv.trim.thrust, dt, false));
  };
  const auto roll = [&](double dt) {
    return ComputeMargins(RollOpenLoop(lv.vehicle, path, TorqueBalanceParams{}, dt, false));
  };
  for (const auto& margins : {std::function<LoopMargins(double)>(speed), std::function<LoopMargins(double)>(roll)}) {
    const LoopMargins c = margins(0.0), s = margins(1e-4), coarse = margins(0.01);
    ASSERT_TRUE(std::isfinite(c.phase_margin_deg));
    EXPECT_NEAR(s.phase_margin_deg, c.phase_margin_deg, 0.5);
    EXPECT_NEAR(s.crossover_rad_s, c.crossover_rad_s, 1e-2 * c.crossover_rad_s);
    EXPECT_LT(coarse.phase_margin_deg, c.phase_margin_deg);  // sampling only loses phase
  }
}

TEST(SpeedRollMargins, EveryDefaultSpeedAndRollLoopIsReportedAndStable) {
  ScenarioParams p;
  p.name = "speed_roll_margins_test";
  const std::vector<double> speeds{0.3, 1.0, 2.0};
  const SpeedRollReports r = SpeedRollLoopReports(ScenarioModel::Build(p), speeds);
  EXPECT_TRUE(r.refused.empty());
  ASSERT_EQ(r.loops.size(), 4 * speeds.size());
  EXPECT_EQ(r.loops[0].name, "speed_U0.3");
  EXPECT_EQ(r.loops[1].name, "speed_U0.3_delay1");
  EXPECT_EQ(r.loops[2].name, "roll_U0.3");
  EXPECT_EQ(r.loops[11].name, "roll_U2_delay1");
  for (const LoopReport& loop : r.loops) {
    EXPECT_TRUE(loop.margins.closed_loop_stable) << loop.name;
    EXPECT_EQ(loop.delay_samples, loop.name.ends_with("_delay1") ? 1 : 0) << loop.name;
  }
  // Without roll feedback there is no roll loop to report.
  p.controller.tvc.duct.mode = TorqueBalanceMode::kFeedforward;
  EXPECT_EQ(SpeedRollLoopReports(ScenarioModel::Build(p), speeds).loops.size(), 2 * speeds.size());
}

}  // namespace
}  // namespace swan
