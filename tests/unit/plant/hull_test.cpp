// Hull 6-DoF checks against closed-form physics (terminal speed, roll balance, metacentric
// period, drift in a current) and against conservation (kinetic energy of free tumbling).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "unit/plant/plant_test_util.hpp"

namespace swan {
namespace {

using test::PlantConfig;
using test::PlantRig;
using test::RunSteps;

TEST(Hull, TerminalSurgeSpeedUnderConstantThrustIsSqrtOfThrustOverD2x) {
  PlantConfig c;  // wrist at home, motors unpowered (held by friction), duct not spinning
  PlantRig r(c);
  r.cmd.prop_speed = 10.0;
  ASSERT_EQ(r.RunSteps(80000), StepStatus::kOk);  // 80 s ≫ (m+X_u̇)/(d2x u) ≈ 3.4 s
  const double thrust = c.environment.water_density * std::pow(c.propeller.diameter, 4) * c.propeller.k_t * 100.0;
  EXPECT_NEAR(r.out.thrust, thrust, 1e-12 * thrust);
  const double u_terminal = std::sqrt(thrust / c.hull.d2x);
  EXPECT_NEAR(r.state.v_b.x(), u_terminal, 1e-4 * u_terminal);
  EXPECT_NEAR(r.state.v_b.tail<2>().norm(), 0.0, 1e-6);
}

TEST(Hull, SteadyRollBalancesPropellerTorqueWithMetacentricRestoring) {
  PlantConfig c;
  PlantRig r(c);
  r.cmd.prop_speed = 15.0;
  ASSERT_EQ(r.RunSteps(150000), StepStatus::kOk);  // roll decay e^{-k1 t/2J} ≈ 2e-8
  const double q_t = c.environment.water_density * std::pow(c.propeller.diameter, 5) * c.propeller.k_q * 225.0;
  const double w_yc = c.hull.mass * c.environment.gravity * c.hull.metacentric_height;
  const EulerAngles e = EulerFromRotation(r.state.q_0b.toRotationMatrix());
  // spin_direction = +1: the screw's reaction on the hull is −Q_T about x_b, so the hull rolls to
  // negative ϑ until −W Y_c sin ϑ = Q_T.
  EXPECT_NEAR(std::sin(e.roll), -q_t / w_yc, 1e-4 * q_t / w_yc);
  EXPECT_NEAR(r.out.duct_rate, 0.0, 1e-15);
}

/// Period from upward zero crossings (linear interpolation) of a sampled signal.
double MeanPeriod(const std::vector<double>& x, double dt) {
  std::vector<double> crossings;
  for (std::size_t k = 1; k < x.size(); ++k) {
    if (x[k - 1] < 0.0 && x[k] >= 0.0) {
      crossings.push_back((static_cast<double>(k) - 1.0 + x[k - 1] / (x[k - 1] - x[k])) * dt);
    }
  }
  if (crossings.size() < 2) return 0.0;
  return (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
}

TEST(Hull, FreeRollAndPitchOscillateWithTheLinearisedMetacentricPeriod) {
  PlantConfig c;
  c.hull.roll_damping_linear = 0.0;
  c.hull.roll_damping_quadratic = 0.0;
  c.hull.rotational_damping_quadratic = 0.0;
  const PlantModel m = c.Build();
  const double w_yc = c.hull.mass * c.environment.gravity * c.hull.metacentric_height;
  const double dt = c.numerics.dt;
  for (const bool roll : {true, false}) {
    InitialConditions ic;
    (roll ? ic.roll : ic.pitch) = DegToRad(1.0);  // amplitude correction (1 + a²/16) ≈ 2e-5
    PlantState s = MakeInitialState(m, ic);
    PlantScratch w = MakeScratch(m, s);
    std::vector<double> angle;
    for (int k = 0; k < 30000; ++k) {
      ASSERT_EQ(StepPlant(m, {}, s, w, nullptr), StepStatus::kOk);
      const EulerAngles e = EulerFromRotation(s.q_0b.toRotationMatrix());
      angle.push_back(roll ? e.roll : e.pitch);
    }
    const double inertia =
        roll ? c.hull.inertia.x() + c.hull.added_inertia.x() : c.hull.inertia.z() + c.hull.added_inertia.z();
    const double expected = kTwoPi * std::sqrt(inertia / w_yc);
    EXPECT_NEAR(MeanPeriod(angle, dt), expected, 1e-3 * expected) << (roll ? "roll" : "pitch");
  }
}

// Free tumbling without damping or restoring: the kinetic energy is a constant of the motion, so
// its relative change is the integrator's error alone. Returns the worst change over `seconds`.
double FreeTumblingEnergyError(HullIntegrator integrator, double dt, bool munk, double seconds) {
  PlantConfig c;
  c.hull.d2x = c.hull.d2y = c.hull.d2z = 0.0;
  c.hull.roll_damping_linear = c.hull.roll_damping_quadratic = 0.0;
  c.hull.rotational_damping_quadratic = 0.0;
  c.hull.metacentric_height = 0.0;
  c.hull.munk_moment = munk;
  c.numerics.hull_integrator = integrator;
  c.numerics.dt = dt;
  const PlantModel m = c.Build();
  PlantState s = MakeInitialState(m, {});
  PlantScratch w = MakeScratch(m, s);
  s.v_b = Vec3(0.8, -0.3, 0.4);
  s.w_b = Vec3(0.7, -0.5, 0.9);
  const double e0 = CalcHullKineticEnergy(m, s.v_b, s.w_b);
  double worst = 0.0;
  const long steps = std::lround(seconds / dt);
  for (long k = 0; k < steps; ++k) {
    EXPECT_EQ(StepPlant(m, {}, s, w, nullptr), StepStatus::kOk);
    worst = std::max(worst, std::abs(CalcHullKineticEnergy(m, s.v_b, s.w_b) - e0) / e0);
  }
  EXPECT_GT(s.w_b.cwiseAbs().minCoeff(), 0.0);  // it really tumbles
  return worst;
}

TEST(Hull, Rk4ConservesKineticEnergyOfFreeTumblingWithAndWithoutMunkTerms) {
  for (const bool munk : {false, true}) {
    EXPECT_LT(FreeTumblingEnergyError(HullIntegrator::kRk4, 1e-3, munk, 20.0), 1e-9) << "munk=" << munk;
  }
}

TEST(Hull, Rk2EnergyErrorIsSmallAndShrinksAtSecondOrder) {
  // The default hull integrator (explicit midpoint): over 20 s at dt = 1 ms the energy moves by
  // less than 1e-6, and halving dt divides that error by about 2² = 4 (RK4 would give 16).
  for (const bool munk : {false, true}) {
    const double e1 = FreeTumblingEnergyError(HullIntegrator::kRk2, 1e-3, munk, 20.0);
    const double e2 = FreeTumblingEnergyError(HullIntegrator::kRk2, 0.5e-3, munk, 20.0);
    EXPECT_LT(e1, 1e-6) << "munk=" << munk;
    EXPECT_GT(e1 / e2, 3.5) << "munk=" << munk;
    EXPECT_LT(e1 / e2, 4.5) << "munk=" << munk;
  }
}

TEST(Hull, DriftsToTheCurrentAlongTheClosedFormOfQuadraticDrag) {
  // Each axis alone: (m + m_a) u̇_r = −d2 u_r|u_r| from u_r(0) = −c gives u_r = −c / (1 + k c t),
  // k = d2 / (m + m_a).
  PlantConfig c;
  c.environment.current = Vec3(0.3, -0.1, 0.2);
  const PlantModel m = c.Build();
  PlantState s = MakeInitialState(m, {});
  PlantScratch w = MakeScratch(m, s);
  ASSERT_EQ(RunSteps(m, {}, s, w, 30000), StepStatus::kOk);
  const double t = s.t;
  const Vec3 v_0 = s.q_0b * s.v_b;  // over ground, world axes
  const Vec3 d2(c.hull.d2x, c.hull.d2y, c.hull.d2z);
  for (int k = 0; k < 3; ++k) {
    const double cur = c.environment.current[k];
    const double kk = d2[k] / (c.hull.mass + c.hull.added_mass[k]);
    const double expected = cur - cur / (1.0 + kk * std::abs(cur) * t);
    EXPECT_NEAR(v_0[k], expected, 1e-5) << "axis " << k;
  }
  EXPECT_LT(s.w_b.norm(), 1e-12);
  // and it gets there: after a long time the relative speed is small
  ASSERT_EQ(RunSteps(m, {}, s, w, 400000), StepStatus::kOk);
  EXPECT_LT((s.q_0b * s.v_b - c.environment.current).norm(), 0.02);
}

}  // namespace
}  // namespace swan
