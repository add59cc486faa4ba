// Trim of steady straight flight against hand balances and against control/min_speed.hpp
// (docs/linearization.md §2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "analysis_test_util.hpp"
#include "swan/common/angles.hpp"
#include "swan/common/rotation.hpp"
#include "swan/control/min_speed.hpp"
#include "swan/wrist/wrist.hpp"

namespace swan {
namespace {

using test::DefaultPlant;

TEST(Trim, LevelThrustBalancesTheQuadraticDragByHand) {
  const PlantModel m = DefaultPlant();
  const HullParams h;
  const PropellerParams pr;
  for (double U : {0.3, 1.0, 2.0}) {
    const TrimResult t = FindTrim(m, {.speed = U, .climb = 0.0});
    ASSERT_TRUE(t.ok) << t.reason;
    // ½ ρ C_d A = d2x = 25 kg/m: T = d2x U², n = √(T/(ρ D⁴ K_T)).
    const double drag = h.d2x * U * U;
    EXPECT_NEAR(t.thrust, drag, 1e-9 * drag) << U;
    EXPECT_NEAR(t.prop_speed, std::sqrt(drag / (1025.0 * std::pow(pr.diameter, 4) * pr.k_t)), 1e-8) << U;
    // Level flight on the low branch: no pitch, no angle of attack, no deflection.
    EXPECT_NEAR(t.pitch, 0.0, 1e-12);
    EXPECT_NEAR(t.angle_of_attack, 0.0, 1e-12);
    EXPECT_NEAR(t.delta_d, 0.0, 1e-12);
    EXPECT_LT(t.residual, 1e-12);
  }
}

TEST(Trim, ClimbSatisfiesTheForceAndMomentBalancesByHand) {
  const PlantModel m = DefaultPlant();
  const HullParams h;
  const double W = h.mass * 9.81;
  for (TrimBranch branch : {TrimBranch::kLow, TrimBranch::kHigh}) {
    const double gamma = DegToRad(2.0);
    const TrimResult t = FindTrim(m, {.speed = 1.0, .climb = gamma, .branch = branch});
    ASSERT_TRUE(t.ok) << t.reason;
    const double u = t.x[kXu], v = t.x[kXv], T = t.thrust, dd = t.delta_d;
    EXPECT_NEAR(std::hypot(u, v), 1.0, 1e-12);
    EXPECT_NEAR(t.pitch - t.angle_of_attack, gamma, 1e-12);
    EXPECT_NEAR(T * std::cos(dd), h.d2x * u * std::abs(u), 1e-9);                                       // surge
    EXPECT_NEAR(T * std::sin(dd), h.d2y * v * std::abs(v), 1e-9);                                       // heave
    EXPECT_NEAR(-h.thrust_arm * T * std::sin(dd), W * h.metacentric_height * std::sin(t.pitch), 1e-9);  // pitch
  }
}

TEST(Trim, LowBranchAngleOfAttackAgreesWithTheSmallAngleFormula) {
  // math.md §7.1: α_low = −1.4°, −2.5°, −3.5° for γ = 1.2°, 2°, 2.5° at 1 m/s (small-angle form).
  const PlantModel m = DefaultPlant();
  const VehicleModelParams vm;
  for (double g_deg : {1.2, 2.0, 2.5}) {
    const TrimResult t = FindTrim(m, {.speed = 1.0, .climb = DegToRad(g_deg)});
    ASSERT_TRUE(t.ok) << t.reason;
    const double formula = LowBranchAngleOfAttack(vm, DegToRad(g_deg), 1.0);
    EXPECT_NEAR(t.angle_of_attack, formula, 0.03 * std::abs(formula)) << g_deg;
  }
}

TEST(Trim, RefusesBeyondTheLowBranchFoldAsMinSpeedSays) {
  const PlantModel m = DefaultPlant();
  const VehicleModelParams vm;
  for (double U : {0.8, 1.0, 1.5}) {
    const double fold = LowBranchMaxClimb(vm, U);
    EXPECT_TRUE(FindTrim(m, {.speed = U, .climb = 0.9 * fold}).ok) << U;
    const TrimResult beyond = FindTrim(m, {.speed = U, .climb = 1.1 * fold});
    EXPECT_FALSE(beyond.ok) << U;
    EXPECT_FALSE(beyond.reason.empty());
  }
}

// The high branch needs more deflection the steeper the climb; MaxClimbAngle (math.md §7) says
// where it reaches δd,max. The bound is stated at the surge speed u, so it is evaluated at the
// trim's u = U cos α.
TEST(Trim, HighBranchClimbLimitAgreesWithMaxClimbAngle) {
  const PlantModel m = DefaultPlant();
  const VehicleModelParams vm;
  const double dd_max = WristParams{}.delta_d_max;
  for (double U : {1.0, 1.2, 1.5}) {
    // Bisection on γ for the steepest climb the trim accepts.
    double lo = 0.0, hi = DegToRad(60.0);
    for (int i = 0; i < 50; ++i) {
      const double mid = 0.5 * (lo + hi);
      (FindTrim(m, {.speed = U, .climb = mid, .branch = TrimBranch::kHigh}).ok ? lo : hi) = mid;
    }
    const TrimResult at = FindTrim(m, {.speed = U, .climb = lo, .branch = TrimBranch::kHigh});
    ASSERT_TRUE(at.ok) << at.reason;
    EXPECT_NEAR(std::abs(at.delta_d), dd_max, 1e-6);
    EXPECT_NEAR(lo, MaxClimbAngle(vm, at.x[kXu], dd_max), DegToRad(0.05)) << U;
    std::printf("U %.2f: steepest high-branch climb %.4f deg, MaxClimbAngle(u) %.4f deg, (U) %.4f deg\n", U,
                RadToDeg(lo), RadToDeg(MaxClimbAngle(vm, at.x[kXu], dd_max)), RadToDeg(MaxClimbAngle(vm, U, dd_max)));
    const TrimResult above = FindTrim(m, {.speed = U, .climb = lo + DegToRad(0.5), .branch = TrimBranch::kHigh});
    EXPECT_FALSE(above.ok);
    EXPECT_NE(above.reason.find("delta_d"), std::string::npos) << above.reason;
  }
}

TEST(Trim, RefusesTheNonPhysicalRootsNewtonCanReach) {
  // At 0.3 m/s the high branch would need |α| > 90° (c/k = 2.3 rad): Newton finds the reversed
  // hull (pitch ≈ 180°, n < 0), which is not a trim of forward flight.
  const TrimResult t = FindTrim(DefaultPlant(), {.speed = 0.3, .climb = DegToRad(5.0), .branch = TrimBranch::kHigh});
  EXPECT_FALSE(t.ok);
  EXPECT_FALSE(t.reason.empty());
}

// The derivative the trim and the linearisation use is the plant's: one StepPlant of 10 µs from a
// state with the wrist at a deflected pose, drives stuck, propeller at its set-point.
TEST(VehicleDerivative, AgreesWithOneShortStepOfThePlant) {
  PlantNumerics num;
  num.dt = 1e-5;
  const PlantModel m = DefaultPlant(num);
  const Deflection d{DegToRad(-8.0), DegToRad(5.0)};
  PlantState s = MakeInitialState(m, InitialConditions{.heading = 0.3, .pitch = 0.1, .roll = -0.05, .speed = 1.0});
  s.theta = SolveThrustIk(m.wrist(), d, 0.0, 0.0).theta;
  s.v_b = Vec3(1.0, 0.05, -0.03);
  s.w_b = Vec3(0.02, 0.04, -0.03);
  s.prop_speed = 10.0;
  PlantScratch w = MakeScratch(m, s);
  const Deflection live = ThrustDeflection(w);
  ASSERT_NEAR(live.delta_d, d.delta_d, 1e-9);
  ASSERT_NEAR(live.delta_r, d.delta_r, 1e-9);
  VehicleState x = VehicleState::Zero();
  x.segment<3>(kXu) = s.v_b;
  x.segment<3>(kXp) = s.w_b;
  x[kXRoll] = -0.05;
  x[kXPitch] = 0.1;
  x[kXHeading] = 0.3;
  x[kXProp] = 10.0;
  VehicleInput u = VehicleInput::Zero();
  u[kUDeltaD] = d.delta_d;
  u[kUDeltaR] = d.delta_r;
  u[kUProp] = 10.0;
  // The plant's screw reaction −s Q_T t_b is not balanced by a spinning duct here.
  u[kURollTorque] = -m.propeller().spin_direction * CalcPropeller(m, 10.0, s.v_b.dot(ThrustAxisBody(d))).torque;
  const VehicleState f = VehicleDerivative(m, x, u);
  const PlantState s0 = s;
  ActuatorCommand cmd;
  cmd.prop_speed = 10.0;
  ASSERT_EQ(StepPlant(m, cmd, s, w), StepStatus::kOk);
  const Vec3 dv = (s.v_b - s0.v_b) / num.dt, dw = (s.w_b - s0.w_b) / num.dt;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(dv[i], f[kXu + i], 1e-4) << i;
    EXPECT_NEAR(dw[i], f[kXp + i], 1e-4) << i;
  }
  const EulerAngles e = EulerFromRotation(s.q_0b.toRotationMatrix());
  EXPECT_NEAR((e.heading - 0.3) / num.dt, f[kXHeading], 1e-4);
  EXPECT_NEAR((e.pitch - 0.1) / num.dt, f[kXPitch], 1e-4);
  EXPECT_NEAR((e.roll + 0.05) / num.dt, f[kXRoll], 1e-4);
  EXPECT_NEAR(-(s.p_0G.y() - s0.p_0G.y()) / num.dt, f[kXDepth], 1e-6);
}

}  // namespace
}  // namespace swan
