// Wrist drives: linear step response against the closed form of the (i, ω) system, Karnopp
// sticking and break-away, and the coupling of the three drives through J⁻ᵀ.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "unit/plant/plant_test_util.hpp"

namespace swan {
namespace {

using test::PlantConfig;
using test::RunSteps;

/// Closed-form response of L i' = u − R i − K_ω ω, J ω' = K_m i − b ω from rest (two real poles).
struct Analytic {
  double i, w, theta;
};
Analytic StepResponse(const DriveParams& p, double u, double t) {
  const double a11 = -p.resistance / p.inductance, a12 = -p.k_omega / p.inductance;
  const double a21 = p.k_m / p.rotor_inertia, a22 = -p.viscous_friction / p.rotor_inertia;
  const double tr = a11 + a22, det = a11 * a22 - a12 * a21;
  const double disc = std::sqrt(tr * tr - 4.0 * det);
  const double l1 = 0.5 * (tr + disc), l2 = 0.5 * (tr - disc);
  const double w_ss = p.k_m * u / (p.resistance * p.viscous_friction + p.k_m * p.k_omega);
  // ω(0) = 0 and ω'(0) = K_m i(0)/J = 0.
  const double w = w_ss * (1.0 - (l2 * std::exp(l1 * t) - l1 * std::exp(l2 * t)) / (l2 - l1));
  const double w_dot = -w_ss * l1 * l2 * (std::exp(l1 * t) - std::exp(l2 * t)) / (l2 - l1);
  const double i = (p.rotor_inertia * w_dot + p.viscous_friction * w) / p.k_m;
  const double theta = w_ss * (t - (l2 / l1 * (std::exp(l1 * t) - 1.0) - l1 / l2 * (std::exp(l2 * t) - 1.0)) / (l2 - l1));
  return {i, w, theta};
}

TEST(Drive, FrictionlessStepResponseMatchesTheClosedFormForEveryIntegrator) {
  struct Case {
    MotorIntegrator integrator;
    int substeps;
    double rel_tol;  // exact: round-off; RK4: O(h⁴); semi-implicit Euler: O(h), h|λ_max| ≈ 4e-3
  };
  for (const Case& k : {Case{MotorIntegrator::kExact, 4, 1e-9}, Case{MotorIntegrator::kRk4, 20, 1e-6},
                        Case{MotorIntegrator::kSemiImplicitEuler, 20, 5e-3}}) {
    PlantConfig c;
    c.drives.coulomb_friction = 0.0;
    c.numerics.motor_integrator = k.integrator;
    c.numerics.motor_substeps = k.substeps;
    const PlantModel m = c.Build();
    const double u = 12.0;
    MotorState ms{0.0, 0.0, false};
    double theta = 0.0;
    const double w_ss = StepResponse(c.drives, u, 1e3).w;
    const int n = static_cast<int>(std::lround(0.5 / m.motor_step()));
    double worst_w = 0.0, worst_i = 0.0, worst_theta = 0.0;
    for (int j = 1; j <= n; ++j) {
      theta += StepDrive(m, u, 0.0, ms);
      const Analytic a = StepResponse(c.drives, u, j * m.motor_step());
      worst_w = std::max(worst_w, std::abs(ms.speed - a.w));
      worst_i = std::max(worst_i, std::abs(ms.current - a.i));
      worst_theta = std::max(worst_theta, std::abs(theta - a.theta));
    }
    const double i_peak = u / c.drives.resistance;
    EXPECT_LT(worst_w, k.rel_tol * w_ss) << static_cast<int>(k.integrator);
    EXPECT_LT(worst_i, k.rel_tol * i_peak) << static_cast<int>(k.integrator);
    EXPECT_LT(worst_theta, k.rel_tol * w_ss * 0.5) << static_cast<int>(k.integrator);
  }
}

TEST(Drive, TorqueBelowDryFrictionKeepsTheShaftExactlyStillAndAboveItBreaksAway) {
  PlantConfig c;
  const PlantModel m = c.Build();
  const DriveParams& p = c.drives;
  // Steady stall torque K_m u / R: below M_r at 0.15 V (0.0075 N·m), above at 0.3 V (0.015 N·m).
  MotorState stuck{0.0, 0.0, true};
  double theta = 0.0;
  for (int j = 0; j < 8000; ++j) {
    theta += StepDrive(m, 0.15, 0.0, stuck);
    ASSERT_EQ(stuck.speed, 0.0);
    ASSERT_TRUE(stuck.stuck);
  }
  EXPECT_EQ(theta, 0.0);
  EXPECT_NEAR(stuck.current, 0.15 / p.resistance, 1e-9);

  MotorState moving{0.0, 0.0, true};
  for (int j = 0; j < 8000; ++j) (void)StepDrive(m, 0.3, 0.0, moving);  // 2 s
  // Slip equilibrium K_m (u − K_ω ω)/R − b ω = M_c.
  const double w_ss = (p.k_m * 0.3 / p.resistance - p.coulomb_friction) / (p.k_m * p.k_omega / p.resistance + p.viscous_friction);
  EXPECT_FALSE(moving.stuck);
  EXPECT_NEAR(moving.speed, w_ss, 1e-6 * w_ss);

  // An external load below M_s is held too; above it the shaft is back-driven.
  MotorState held{0.0, 0.0, true};
  for (int j = 0; j < 4000; ++j) (void)StepDrive(m, 0.0, 0.009, held);
  EXPECT_EQ(held.speed, 0.0);
  MotorState driven{0.0, 0.0, true};
  for (int j = 0; j < 4000; ++j) (void)StepDrive(m, 0.0, 0.011, driven);
  EXPECT_LT(driven.speed, 0.0);
}

TEST(Drive, AVoltageBelowBreakAwayLeavesTheWristExactlyWhereItIsInTheFullPlant) {
  PlantConfig c;
  const PlantModel m = c.Build();
  PlantState s = MakeInitialState(m, {});
  const Vec3 theta0 = s.theta;
  ActuatorCommand cmd;
  cmd.motor_voltage = Vec3(0.15, -0.1, 0.12);
  ASSERT_EQ(RunSteps(m, cmd, s, 2000), StepStatus::kOk);
  EXPECT_EQ(s.theta, theta0);
  for (const MotorState& ms : s.motor) EXPECT_EQ(ms.speed, 0.0);
}

TEST(Drive, PureDuctSpinLoadsEachMotorWithAThirdOfTheDuctTorqueThroughTheGear) {
  PlantConfig c;
  c.drives.gear_efficiency = 0.8;
  const PlantModel m = c.Build();
  const Mat3 J = CalcJacobian(m.wrist(), m.wrist().theta_home(), Mat3::Identity());
  const double sigma_rate = -6.0;
  const WristLoads L = CalcWristLoads(m, Mat3::Identity(), J.inverse(), Vec3::Constant(sigma_rate), Vec3::Zero());
  const double q = c.duct.k_d * sigma_rate * std::abs(sigma_rate);  // drive torque the legs deliver
  EXPECT_NEAR(L.duct_rate, sigma_rate, 1e-12);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(L.joint_torque[k], q / 3.0, 1e-12);
    EXPECT_NEAR(L.shaft_torque[k], q / 3.0 / (c.drives.gear_ratio * 0.8), 1e-14);
  }
}

TEST(Drive, WristLoadsObeyVirtualWorkAtATiltedPose) {
  PlantConfig c;
  const PlantModel m = c.Build();
  const IkResult ik = SolveThrustIk(m.wrist(), {DegToRad(12.0), DegToRad(-20.0)}, 0.7, 0.0);
  const FkResult fk = SolveFk(m.wrist(), ik.theta, nullptr);
  ASSERT_NE(fk.status, FkStatus::kNotConverged);
  const Mat3 J_inv = CalcJacobian(m.wrist(), ik.theta, fk.R_sp).inverse();
  const Vec3 theta_rate(0.9, -0.4, 1.3), theta_accel(3.0, 1.0, -2.0);
  const WristLoads L = CalcWristLoads(m, fk.R_sp, J_inv, theta_rate, theta_accel);
  // Power at the joints equals power delivered to the platform: τ·θ̇ = m·ω.
  EXPECT_NEAR(L.joint_torque.dot(theta_rate), L.moment_s.dot(L.omega_s), 1e-12);
  // and the joint torques agree with the wrist's own statics.
  EXPECT_LT((L.joint_torque - CalcJointTorques(m.wrist(), ik.theta, fk.R_sp, L.moment_s)).norm(), 1e-12);
}

TEST(Drive, EqualVoltagesSpinTheCentredDuctAndEveryMotorCarriesAThirdOfItsTorque) {
  PlantConfig c;
  const PlantModel m = c.Build();
  PlantState s = MakeInitialState(m, {});
  ActuatorCommand cmd;
  cmd.motor_voltage = Vec3::Constant(-12.0);
  PlantOutputs out;
  ASSERT_EQ(RunSteps(m, cmd, s, 3000, &out), StepStatus::kOk);
  ASSERT_LT(out.duct_rate, -1.0);
  const double sigma_rate = s.motor[0].speed / c.drives.gear_ratio;  // centred: σ̇ = θ̇_i
  const double q = c.duct.k_d * sigma_rate * std::abs(sigma_rate);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(s.motor[static_cast<std::size_t>(k)].speed, s.motor[0].speed, 1e-9);
    EXPECT_NEAR(out.motor_load[k], q / (3.0 * c.drives.gear_ratio), 1e-3 * std::abs(q) / 300.0);
  }
  // The hull feels the water torque on the duct about x_b (steady spin: no inertial part).
  EXPECT_NEAR(out.moment_b.x(), out.duct_torque, 1e-3 * std::abs(out.duct_torque));
  EXPECT_NEAR(out.duct_torque, -q, 1e-3 * std::abs(q));
  EXPECT_NEAR(std::acos(std::clamp(out.t_b.x(), -1.0, 1.0)), 0.0, 1e-9);  // untilted
}

}  // namespace
}  // namespace swan
