// Wrist drives: linear step response against the closed form of the (i, ω) system, Karnopp
// sticking and break-away, and the coupling of the three drives through J⁻ᵀ.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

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
  const double theta =
      w_ss * (t - (l2 / l1 * (std::exp(l1 * t) - 1.0) - l1 / l2 * (std::exp(l2 * t) - 1.0)) / (l2 - l1));
  return {i, w, theta};
}

/// Closed form of L i' = u − R i − K_ω ω, J ω' = K_m i − b ω − d with constant (u, d) from any
/// (i0, ω0), by Sylvester's formula e^{At} = P1 e^{λ1 t} + P2 e^{λ2 t} (two real poles); θ is the
/// integral of ω from t = 0. Independent of the code's series for the matrix exponential.
class LinearDrive {
 public:
  LinearDrive(const DriveParams& p, double u, double d)
      : a11_(-p.resistance / p.inductance),
        a12_(-p.k_omega / p.inductance),
        a21_(p.k_m / p.rotor_inertia),
        a22_(-p.viscous_friction / p.rotor_inertia) {
    const double tr = a11_ + a22_, det = a11_ * a22_ - a12_ * a21_;
    const double disc = std::sqrt(tr * tr - 4.0 * det);
    l1_ = 0.5 * (tr + disc);
    l2_ = 0.5 * (tr - disc);
    const double c1 = u / p.inductance, c2 = -d / p.rotor_inertia;  // x' = A x + c
    ip_ = -(a22_ * c1 - a12_ * c2) / det;
    wp_ = -(-a21_ * c1 + a11_ * c2) / det;
  }
  Analytic At(double t, double i0, double w0) const {
    const double di = i0 - ip_, dw = w0 - wp_;
    const double e1 = std::exp(l1_ * t), e2 = std::exp(l2_ * t);
    const double g1 = (e1 - 1.0) / l1_, g2 = (e2 - 1.0) / l2_;
    // Rows of P1 = (A − λ2)/(λ1 − λ2) and P2 = (A − λ1)/(λ2 − λ1) applied to (di, dw).
    const double p1i = ((a11_ - l2_) * di + a12_ * dw) / (l1_ - l2_),
                 p1w = (a21_ * di + (a22_ - l2_) * dw) / (l1_ - l2_);
    const double p2i = ((a11_ - l1_) * di + a12_ * dw) / (l2_ - l1_),
                 p2w = (a21_ * di + (a22_ - l1_) * dw) / (l2_ - l1_);
    return {ip_ + p1i * e1 + p2i * e2, wp_ + p1w * e1 + p2w * e2, wp_ * t + p1w * g1 + p2w * g2};
  }
  /// First t in (0, t_max] with ω(t) = 0 (ω0 ≠ 0), by bisection to machine precision.
  double ZeroOfSpeed(double i0, double w0, double t_max) const {
    double lo = 0.0, hi = t_max;
    EXPECT_LT(At(hi, i0, w0).w * w0, 0.0) << "no zero crossing of the speed before t_max";
    for (int k = 0; k < 200 && hi - lo > 1e-16; ++k) {
      const double mid = 0.5 * (lo + hi);
      (At(mid, i0, w0).w * w0 > 0.0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }

 private:
  double a11_, a12_, a21_, a22_, l1_{0.0}, l2_{0.0}, ip_{0.0}, wp_{0.0};
};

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
  const double w_ss =
      (p.k_m * 0.3 / p.resistance - p.coulomb_friction) / (p.k_m * p.k_omega / p.resistance + p.viscous_friction);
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

// A coasting drive (u = 0, no load) brakes against Coulomb friction and its own back-EMF current
// and stops at t*, then stays stuck while the current decays. The sub-step (none of them divides
// t*) must find the stop far inside one sub-step: the stop angle to a millionth of the angle
// travelled in the last sub-step before t*, and the current after the stop decaying over exactly
// the time left after t*. Semi-implicit Euler, first order, only has to stop exactly and within
// its own integration error.
TEST(Drive, ACoastingDriveStopsAtTheClosedFormTimeAndAngleInsideTheSubStep) {
  struct Case {
    MotorIntegrator integrator;
    int substeps;
    double angle_tol;    // × the angle travelled in [t* − h, t*]
    double current_tol;  // relative
  };
  const Case cases[] = {{MotorIntegrator::kExact, 2, 1e-6, 1e-9},
                        {MotorIntegrator::kExact, 3, 1e-6, 1e-9},
                        {MotorIntegrator::kRk4, 20, 1e-4, 1e-7}};  // RK4 at h = 50 µs: O((h λ)^4)
  const double w0 = 28.0;                                          // t* = 0.122 s, no multiple of any h here
  for (const Case& k : cases) {
    PlantConfig c;
    c.numerics.motor_integrator = k.integrator;
    c.numerics.motor_substeps = k.substeps;
    const PlantModel m = c.Build();
    const DriveParams& p = c.drives;
    const double h = m.motor_step();
    const LinearDrive slip(p, 0.0, p.coulomb_friction);
    const double t_stop = slip.ZeroOfSpeed(0.0, w0, 1.0);
    const Analytic at_stop = slip.At(t_stop, 0.0, w0);
    ASSERT_LT(std::abs(p.k_m * at_stop.i), m.static_friction()) << "the friction must hold the shaft at t*";
    const double frac = t_stop / h - std::floor(t_stop / h);
    ASSERT_GT(frac, 0.1) << "h must not divide t*";
    ASSERT_LT(frac, 0.9) << "h must not divide t*";
    const double last_sub_step = at_stop.theta - slip.At(t_stop - h, 0.0, w0).theta;

    MotorState ms{0.0, w0, false};
    double theta = 0.0;
    const int n_stop = static_cast<int>(std::ceil(t_stop / h));
    for (int j = 1; j < n_stop; ++j) {
      theta += StepDrive(m, 0.0, 0.0, ms);
      ASSERT_GT(ms.speed, 0.0) << "stopped before t* at sub-step " << j;
    }
    theta += StepDrive(m, 0.0, 0.0, ms);  // the sub-step holding t*
    EXPECT_EQ(ms.speed, 0.0);
    EXPECT_TRUE(ms.stuck);
    EXPECT_LT(std::abs(theta - at_stop.theta), k.angle_tol * last_sub_step)
        << static_cast<int>(k.integrator) << " h=" << h << ": " << theta << " vs " << at_stop.theta;
    std::printf("coasting stop, integrator %d, h = %.4g ms: stop-angle error %.2e rad (last sub-step %.2e rad)\n",
                static_cast<int>(k.integrator), 1e3 * h, std::abs(theta - at_stop.theta), last_sub_step);
    const int n_end = n_stop + 40;
    for (int j = n_stop + 1; j <= n_end; ++j) {
      theta += StepDrive(m, 0.0, 0.0, ms);
      ASSERT_EQ(ms.speed, 0.0);
    }
    const double i_end = at_stop.i * std::exp(-(n_end * h - t_stop) * p.resistance / p.inductance);
    EXPECT_LT(std::abs(ms.current - i_end), k.current_tol * std::abs(at_stop.i))
        << static_cast<int>(k.integrator) << ": " << ms.current << " vs " << i_end;
  }

  PlantConfig c;
  c.numerics.motor_integrator = MotorIntegrator::kSemiImplicitEuler;
  c.numerics.motor_substeps = 20;
  const PlantModel m = c.Build();
  const LinearDrive slip(c.drives, 0.0, c.drives.coulomb_friction);
  const double t_stop = slip.ZeroOfSpeed(0.0, w0, 1.0);
  MotorState ms{0.0, w0, false};
  double theta = 0.0;
  int j = 0;
  while (!ms.stuck && j < 10000) {
    theta += StepDrive(m, 0.0, 0.0, ms);
    ++j;
  }
  EXPECT_EQ(ms.speed, 0.0);
  EXPECT_NEAR(j * m.motor_step(), t_stop, 0.01 * t_stop);  // O(h λ) with h λ_max ≈ 4.4e-3
  EXPECT_NEAR(theta, slip.At(t_stop, 0.0, w0).theta, 0.005 * theta);
}

// A drive turning at +30 rad/s is reversed by −6 V: its speed passes zero where the drive torque
// is 30 times the stiction, so it must go straight on into the other direction with the friction
// reversed (no sub-step at rest), along the two-phase closed form. Located switches make the error
// independent of h, where ending the crossing sub-step at rest lost up to |ω̇| h ≈ 1.5 rad/s.
TEST(Drive, AForcedReversalFollowsTheTwoPhaseClosedFormAtAnySubStep) {
  for (const int substeps : {2, 4}) {
    PlantConfig c;
    c.numerics.motor_substeps = substeps;
    const PlantModel m = c.Build();
    const DriveParams& p = c.drives;
    const double h = m.motor_step(), u = -6.0, w0 = 30.0;
    const LinearDrive forward(p, u, p.coulomb_friction), backward(p, u, -p.coulomb_friction);
    const double t1 = forward.ZeroOfSpeed(0.0, w0, 1.0);
    const Analytic at_t1 = forward.At(t1, 0.0, w0);
    ASSERT_GT(std::abs(p.k_m * at_t1.i), 10.0 * m.static_friction());
    const int n = static_cast<int>(std::ceil(t1 / h)) + 7;  // a few sub-steps after the reversal
    MotorState ms{0.0, w0, false};
    double theta = 0.0, worst_w = 0.0;
    for (int j = 1; j <= n; ++j) {
      theta += StepDrive(m, u, 0.0, ms);
      const double t = j * h;
      const Analytic a = t < t1 ? forward.At(t, 0.0, w0) : backward.At(t - t1, at_t1.i, 0.0);
      worst_w = std::max(worst_w, std::abs(ms.speed - a.w));
      EXPECT_FALSE(ms.stuck) << "sub-step " << j;
    }
    const Analytic end = backward.At(n * h - t1, at_t1.i, 0.0);
    EXPECT_LT(end.w, -1.0);  // well into the reverse motion
    // Ending the crossing sub-step at rest would lose up to |ω̇(t1)| h of speed, and that times the
    // time since of angle; the switch located to h/2^20 leaves a millionth of it.
    const double loss = std::abs(p.k_m * at_t1.i + p.coulomb_friction) / p.rotor_inertia * h;
    EXPECT_LT(worst_w, 1e-5 * loss) << "h = " << h;
    EXPECT_LT(std::abs(theta - (at_t1.theta + end.theta)), 1e-5 * loss * (n * h - t1)) << "h = " << h;
    EXPECT_LT(std::abs(ms.current - end.i), 1e-6) << "h = " << h;
    std::printf("reversal h = %g ms: speed error %.2e rad/s (clamp scale %.3g), angle error %.2e rad\n", 1e3 * h,
                worst_w, loss, std::abs(theta - (at_t1.theta + end.theta)));
  }
}

// Stuck at first, the current of a step voltage lifts K_m i above M_s at a time t_b that the
// sub-step does not divide: the break-away must happen at t_b, not at the next sub-step start.
TEST(Drive, ABreakAwayHappensInsideTheSubStepAtTheClosedFormTime) {
  PlantConfig c;
  c.drives.static_friction_ratio = 1.5;  // the friction drops from M_s to M_c at break-away
  const PlantModel m = c.Build();
  const DriveParams& p = c.drives;
  const double h = m.motor_step(), u = 0.5;
  // While stuck: i(t) = (u/R)(1 − e^{−R t/L}); K_m i(t_b) = M_s.
  const double i_b = m.static_friction() / p.k_m;
  const double t_b = -p.inductance / p.resistance * std::log(1.0 - i_b * p.resistance / u);
  const double frac = t_b / h - std::floor(t_b / h);
  ASSERT_GT(frac, 0.1);
  ASSERT_LT(frac, 0.9);
  const LinearDrive slip(p, u, p.coulomb_friction);
  const int n = static_cast<int>(std::ceil(t_b / h)) + 5;
  MotorState ms{0.0, 0.0, true};
  double theta = 0.0;
  for (int j = 1; j <= n; ++j) {
    theta += StepDrive(m, u, 0.0, ms);
    EXPECT_EQ(ms.stuck, j * h < t_b) << "sub-step " << j;
  }
  const Analytic a = slip.At(n * h - t_b, i_b, 0.0);
  EXPECT_LT(std::abs(ms.speed - a.w), 1e-6 * a.w) << ms.speed << " vs " << a.w;
  EXPECT_LT(std::abs(theta - a.theta), 1e-6 * a.theta) << theta << " vs " << a.theta;
}

/// The three coupled drives of the full plant for 0.3 s under open-loop voltages
/// u_j = u0 + 3 V sin(2π 4 Hz t + 2.1 j), with the duct free to spin; around u0 = 1 V the drives
/// stop, stick, break away and reverse, at u0 = 6 V they run one way against a large duct torque.
/// Returns the joint-angle error against the same run at 256 sub-steps per plant step.
double CoupledDriveError(int substeps, double platform_inertia, double u0) {
  auto run = [&](int n) {
    PlantConfig c;
    c.numerics.motor_substeps = n;
    c.duct.inertia_axial = c.duct.inertia_transverse = platform_inertia;
    const PlantModel m = c.Build();
    PlantState s = MakeInitialState(m, {});
    PlantScratch w = MakeScratch(m, s);
    ActuatorCommand cmd;
    for (int k = 0; k < 300; ++k) {
      const double t = k * c.numerics.dt;
      for (int j = 0; j < 3; ++j) cmd.motor_voltage[j] = u0 + 3.0 * std::sin(kTwoPi * 4.0 * t + 2.1 * j);
      EXPECT_EQ(StepPlant(m, cmd, s, w, nullptr), StepStatus::kOk);
    }
    return Vec3(s.theta);
  };
  return (run(substeps) - run(256)).norm();
}

// The loads are held over each sub-step at its midpoint and the stick–slip switches are located,
// so with a massless moving frame the sub-step error is second order: halving h quarters it.
// The platform inertia enters the loads with the last sub-step's θ̈, the one first-order term
// left; its reflected inertia is 0.3 % of the rotor's, and the error stays at a few µrad.
// (The earlier step, with the loads at the sub-step start, a crossing sub-step ended at rest and a
// stick band of 2 M_c h/J, gave 1.4e-5, 3.2e-4 and 3.4e-4 rad at 2 sub-steps in the three cases.)
TEST(Drive, TheCoupledDriveSubStepIsSecondOrderInTheLoadsAndFrictionSwitches) {
  const double e1 = CoupledDriveError(1, 0.0, 6.0), e2 = CoupledDriveError(2, 0.0, 6.0),
               e4 = CoupledDriveError(4, 0.0, 6.0);
  std::printf("massless frame, 6 V: joint-angle error %.3e / %.3e / %.3e rad at 1 / 2 / 4 sub-steps\n", e1, e2, e4);
  EXPECT_GT(e1 / e2, 3.5);
  EXPECT_GT(e2 / e4, 3.5);
  EXPECT_LT(e2, 1e-7);

  const double s2 = CoupledDriveError(2, 0.0, 1.0);  // stops and reversals
  std::printf("massless frame, 1 V: joint-angle error %.3e rad at 2 sub-steps\n", s2);
  EXPECT_LT(s2, 1e-8);

  const double d2 = CoupledDriveError(2, 0.01, 1.0), d4 = CoupledDriveError(4, 0.01, 1.0);
  std::printf("default frame inertia, 1 V: joint-angle error %.3e / %.3e rad at 2 / 4 sub-steps\n", d2, d4);
  EXPECT_LT(d2, 1e-5);
  EXPECT_GT(d2 / d4, 1.8);
}

TEST(Drive, AVoltageBelowBreakAwayLeavesTheWristExactlyWhereItIsInTheFullPlant) {
  PlantConfig c;
  const PlantModel m = c.Build();
  PlantState s = MakeInitialState(m, {});
  PlantScratch w = MakeScratch(m, s);
  const Vec3 theta0 = s.theta;
  ActuatorCommand cmd;
  cmd.motor_voltage = Vec3(0.15, -0.1, 0.12);
  ASSERT_EQ(RunSteps(m, cmd, s, w, 2000), StepStatus::kOk);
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
  test::PlantRig r(c);
  r.cmd.motor_voltage = Vec3::Constant(-12.0);
  ASSERT_EQ(r.RunSteps(3000), StepStatus::kOk);
  const PlantState& s = r.state;
  const PlantOutputs& out = r.out;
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
