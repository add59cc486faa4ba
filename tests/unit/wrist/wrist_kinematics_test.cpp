// IK, the three-term command and FK of the coaxial spherical wrist (math.md §3.3, §3.4, §3.7).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "swan/common/rotation.hpp"
#include "swan/wrist/wrist.hpp"
#include "unit/wrist/wrist_test_util.hpp"

namespace swan {
namespace {

using test::DefaultWrist;
using test::RandomPose;
using test::RotationDistance;
using test::Sampler;

TEST(WristIk, HomeAnglesAre90_210_330DegreesForTheDefaultGeometry) {
  const WristModel m = DefaultWrist();
  EXPECT_NEAR(RadToDeg(m.theta_home()[0]), 90.0, 1e-12);
  EXPECT_NEAR(RadToDeg(m.theta_home()[1]), 210.0, 1e-12);
  EXPECT_NEAR(RadToDeg(m.theta_home()[2]), 330.0, 1e-12);
  const IkResult r = SolveIk(m, Mat3::Identity());
  EXPECT_EQ(r.status, IkStatus::kOk);
  EXPECT_LT((r.theta - m.theta_home()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(WristIk, EveryLegClosesAndStaysOnTheWPlusBranch) {
  const WristModel m = DefaultWrist();
  Sampler s(11);
  for (int k = 0; k < 500; ++k) {
    const Mat3 R = TiltTorsion(s.Uniform(-kPi, kPi), s.Uniform(0, m.tilt_limit()), s.Uniform(-20, 20));
    const IkResult r = SolveIk(m, R);
    ASSERT_EQ(r.status, IkStatus::kOk);
    EXPECT_LT(ClosureResidual(m, r.theta, R).cwiseAbs().maxCoeff(), 1e-14);
    for (int i = 0; i < 3; ++i) {
      const Vec3 w = ProximalAxis(m, r.theta[i]);
      const Vec3 v = DistalAxis(m, i, R);
      EXPECT_LT(Vec3::UnitZ().cross(w).dot(v), 0.0);              // s = +1: every B_ii < 0
      EXPECT_LE(std::fabs(r.theta[i] - m.theta_home()[i]), kPi);  // representative near home
    }
  }
}

TEST(WristIk, EachLegIsUnwrappedToTheTurnOfItsPreviousAngle) {
  const WristModel m = DefaultWrist();
  const Mat3 R = TiltTorsion(0.4, DegToRad(20), 1.0);
  const IkResult base = SolveIk(m, R);
  const Vec3 turns(3.0, -2.0, 7.0);
  const Vec3 prev = base.theta + kTwoPi * turns + Vec3(0.3, -0.2, 0.1);  // nearby, other turns
  const IkResult r = SolveIk(m, R, &prev);
  EXPECT_LT((r.theta - (base.theta + kTwoPi * turns)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(WristIk, RotatingTheOrientationAboutTheHullAxisShiftsAllJointsEqually) {
  // Lemma of math.md §3.4: IK(Rz(c) R) = IK(R) + c·1.
  const WristModel m = DefaultWrist();
  Sampler s(5);
  for (int k = 0; k < 100; ++k) {
    const Mat3 R = TiltTorsion(s.Uniform(-kPi, kPi), s.Uniform(0, m.tilt_limit()), s.Uniform(-kPi, kPi));
    const double c = s.Uniform(-30, 30);
    const IkResult r0 = SolveIk(m, R);
    const Vec3 expected = r0.theta + Vec3::Constant(c);
    const IkResult r1 = SolveIk(m, Rz(c) * R, &expected);
    EXPECT_LT((r1.theta - expected).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(WristFk, FkOfTheThreeTermCommandReturnsTheCommandedThrustAndDuctOverSeveralTurns) {
  const WristModel m = DefaultWrist();
  Sampler s(2024);
  const std::vector<double> tilts_deg{0.0, 1e-7, 0.5, 5, 10, 15, 20, 25, 30, 34, 35};
  int count = 0;
  for (double tilt_deg : tilts_deg) {
    for (int ia = 0; ia < 24; ++ia) {
      const double a = -kPi + ia * (kTwoPi / 24) + s.Uniform(0, 0.1);
      for (int id = 0; id < 9; ++id) {
        const double sigma = -3.0 * kTwoPi + id * (6.0 * kTwoPi / 8) + s.Uniform(-1, 1);
        const double tilt = DegToRad(tilt_deg);
        const Deflection d = ToDeflection({tilt, a});
        const IkResult ik = SolveThrustIk(m, d, sigma, 0.0);
        ASSERT_EQ(ik.status, IkStatus::kOk);
        const Mat3 R_cmd = ThrustIkOrientation(d, tilt, sigma, 0.0);
        EXPECT_LT(ClosureResidual(m, ik.theta, R_cmd).cwiseAbs().maxCoeff(), 1e-13);

        const FkResult cold = SolveFk(m, ik.theta);
        ASSERT_EQ(cold.status, FkStatus::kOk) << tilt_deg << " " << a << " " << sigma;
        EXPECT_LT(RotationDistance(cold.R_sp, R_cmd), 1e-9);
        EXPECT_NEAR(cold.deflection.delta_d, d.delta_d, 1e-9);
        EXPECT_NEAR(cold.deflection.delta_r, d.delta_r, 1e-9);
        EXPECT_NEAR(cold.duct_angle, sigma, 1e-9);  // multi-turn, not wrapped
        EXPECT_LT(cold.residual, 1e-12);

        // Warm start from a slightly different orientation converges in a few iterations.
        const Mat3 guess = ExpSo3(Vec3(1e-3, -2e-3, 1.5e-3)) * R_cmd;
        const FkResult warm = SolveFk(m, ik.theta, &guess);
        ASSERT_EQ(warm.status, FkStatus::kOk);
        EXPECT_LE(warm.iterations, 3);
        EXPECT_LT(RotationDistance(warm.R_sp, R_cmd), 1e-9);
        EXPECT_NEAR(warm.duct_angle, sigma, 1e-9);
        ++count;
      }
    }
  }
  EXPECT_EQ(count, 11 * 24 * 9);
}

TEST(WristFk, ColdStartConvergesWithinSixIterationsUpToTheTiltLimit) {
  const WristModel m = DefaultWrist();
  Sampler s(77);
  int worst = 0;
  for (int k = 0; k < 500; ++k) {
    const Mat3 R = TiltTorsion(s.Uniform(-kPi, kPi), s.Uniform(0, m.tilt_limit()), s.Uniform(-kPi, kPi));
    const IkResult ik = SolveIk(m, R);
    const FkResult fk = SolveFk(m, ik.theta);
    ASSERT_EQ(fk.status, FkStatus::kOk);
    EXPECT_LT(RotationDistance(fk.R_sp, R), 1e-9);
    worst = std::max(worst, fk.iterations);
  }
  EXPECT_LE(worst, 6);
}

TEST(WristFk, TheClosedFormJacobianInverseAndDeterminantMatchAGeneralInverseOfCalcJacobian) {
  // FK fills J⁻¹ = A⁻¹B and det J = det A / Π B_ii from its last evaluation; the independent
  // route is CalcJacobian at the converged pose, inverted and expanded by Eigen's LU.
  const WristModel m = DefaultWrist();
  Sampler s(91);
  for (int k = 0; k < 300; ++k) {
    const Mat3 R = TiltTorsion(s.Uniform(-kPi, kPi), s.Uniform(0, m.tilt_limit()), s.Uniform(-kPi, kPi));
    const FkResult fk = SolveFk(m, SolveIk(m, R).theta);
    ASSERT_EQ(fk.status, FkStatus::kOk);
    const Mat3 J = CalcJacobian(m, SolveIk(m, R).theta, fk.R_sp);
    EXPECT_LT((fk.jacobian - J).norm(), 1e-12 * J.norm());
    EXPECT_NEAR(fk.jacobian_det, J.determinant(), 1e-10 * std::abs(J.determinant()));
    const Mat3 J_inv = J.inverse();
    EXPECT_LT((fk.jacobian_inverse - J_inv).norm(), 1e-9 * J_inv.norm());
    EXPECT_LT((fk.jacobian_inverse * J - Mat3::Identity()).norm(), 1e-12);
  }
}

TEST(WristFk, AddingTheSameAngleToAllJointsRotatesThePlatformAboutTheHullAxis) {
  const WristModel m = DefaultWrist();
  Sampler s(9);
  for (int k = 0; k < 200; ++k) {
    const double tilt = s.Uniform(0, m.tilt_limit()), a = s.Uniform(-kPi, kPi);
    const Mat3 R = TiltTorsion(a, tilt, s.Uniform(-kPi, kPi));
    const Vec3 theta = SolveIk(m, R).theta;
    const FkResult f0 = SolveFk(m, theta);
    const double c = s.Uniform(-4 * kTwoPi, 4 * kTwoPi);
    const FkResult f1 = SolveFk(m, theta + Vec3::Constant(c));
    ASSERT_EQ(f1.status, FkStatus::kOk);
    EXPECT_LT(RotationDistance(f1.R_sp, Rz(c) * f0.R_sp), 1e-9);
    EXPECT_NEAR(f1.duct_angle - f0.duct_angle, c, 1e-9);  // duct advances by c, turns included
    // The thrust axis precesses: same tilt, azimuth + c.
    const TiltAzimuth t0 = ToTiltAzimuth(f0.deflection), t1 = ToTiltAzimuth(f1.deflection);
    EXPECT_NEAR(t1.tilt, t0.tilt, 1e-9);
    if (tilt > 1e-3) {
      EXPECT_NEAR(WrapPi(t1.azimuth - t0.azimuth - c), 0.0, 1e-8);
    }
  }
}

TEST(WristFk, TheAlpha2RightAngleTwinClosesButIsRejected) {
  const WristModel m = DefaultWrist();
  const Mat3 R = TiltTorsion(0.7, DegToRad(25), 2.0);
  const Vec3 theta = SolveIk(m, R).theta;
  const Mat3 twin = R * Rz(kPi);
  EXPECT_LT(ClosureResidual(m, theta, twin).cwiseAbs().maxCoeff(), 1e-14);  // a genuine solution
  EXPECT_TRUE(IsWorkingMode(m, theta, R));
  EXPECT_FALSE(IsWorkingMode(m, theta, twin));
  // Warm-started right at the twin, FK must still return the working-mode solution.
  const FkResult fk = SolveFk(m, theta, &twin);
  ASSERT_NE(fk.status, FkStatus::kNotConverged);
  EXPECT_LT(RotationDistance(fk.R_sp, R), 1e-9);
  EXPECT_NEAR(WrapPi(fk.duct_angle - 2.0), 0.0, 1e-9);  // not 2.0 + π
}

TEST(WristFk, FarOffGuessesStillEndInTheWorkingMode) {
  const WristModel m = DefaultWrist();
  Sampler s(31);
  for (int k = 0; k < 200; ++k) {
    const auto [R, theta] = RandomPose(m, s);
    const Mat3 guess = ExpSo3(Vec3(s.Uniform(-2, 2), s.Uniform(-2, 2), s.Uniform(-2, 2)));
    const FkResult fk = SolveFk(m, theta, &guess);
    ASSERT_NE(fk.status, FkStatus::kNotConverged);
    EXPECT_LT(RotationDistance(fk.R_sp, R), 1e-9);
  }
}

TEST(WristFk, JointAnglesOfNoAssemblyReportNotConvergedWithoutNan) {
  const WristModel m = DefaultWrist();
  // Legs 120° away from their home offsets: no working-mode pose closes all three.
  const Vec3 theta(DegToRad(90), DegToRad(90), DegToRad(90));
  const FkResult fk = SolveFk(m, theta);
  EXPECT_EQ(fk.status, FkStatus::kNotConverged);
  EXPECT_TRUE(fk.R_sp.allFinite());
  EXPECT_TRUE(std::isfinite(fk.duct_angle));
  EXPECT_TRUE(std::isfinite(fk.residual));
  EXPECT_GT(fk.residual, 1e-3);
}

TEST(WristIk, AnUnreachableTiltIsScaledBackAlongItsAzimuth) {
  const WristModel m = DefaultWrist();
  for (double tilt_deg : {46.0, 60.0, 89.0, 120.0, 179.0}) {
    const double a = 0.9, sigma = -1.3;
    const Mat3 R = TiltTorsion(a, DegToRad(tilt_deg), sigma);
    const IkResult r = SolveIk(m, R);
    ASSERT_EQ(r.status, IkStatus::kScaledBack) << tilt_deg;
    ASSERT_TRUE(r.theta.allFinite());
    EXPECT_LT(r.tilt, DegToRad(tilt_deg));
    EXPECT_GT(r.tilt, DegToRad(30));
    // The joints realise Tilt(a, ε') Rz(σ) with the same azimuth and torsion.
    const FkResult fk = SolveFk(m, r.theta);
    ASSERT_EQ(fk.status, FkStatus::kOk);
    EXPECT_LT(RotationDistance(fk.R_sp, TiltTorsion(a, r.tilt, sigma)), 1e-9);
    // It stops at the policy floor of the cheap indices (math.md §3.6).
    const SingularityMeasures sm = CalcSingularity(m, r.theta, fk.R_sp);
    EXPECT_NEAR(std::min(sm.serial, sm.parallel), kWristMinIndex, 1e-6);
  }
}

TEST(WristIk, TheThreeTermCommandScalesBackAnUnreachableThrustKeepingItsLevelAzimuth) {
  const WristModel m = DefaultWrist();
  const Deflection d = ToDeflection({DegToRad(55), 2.2});
  const double sigma = 7.5;
  const IkResult r = SolveThrustIk(m, d, sigma, 0.0);
  ASSERT_EQ(r.status, IkStatus::kScaledBack);
  ASSERT_TRUE(r.theta.allFinite());
  const FkResult fk = SolveFk(m, r.theta);
  const TiltAzimuth got = ToTiltAzimuth(fk.deflection);
  EXPECT_NEAR(got.tilt, r.tilt, 1e-9);
  EXPECT_NEAR(WrapPi(got.azimuth - 2.2), 0.0, 1e-9);
  EXPECT_NEAR(fk.duct_angle, sigma, 1e-9);
}

TEST(WristIk, TheCarriedThreeTermCommandAgreesWithTheDirectOneOverManyTurns) {
  // A servo-rate sequence: the duct spins (σ steps of up to 0.03 rad), the roll wanders, the
  // request changes every 10 ticks by a small amount and now and then jumps (a new leg), and once
  // it asks for an unreachable tilt. The carried call must give the joint angles of the direct one
  // to rounding, and must really run on the carried path most of the time.
  const WristModel m = DefaultWrist();
  Sampler rng(123);
  ThrustIkCarry carry;
  Vec3 prev_direct = m.theta_home(), prev_carried = m.theta_home();
  double sigma = 0.0, worst = 0.0;
  Deflection d{DegToRad(-6.0), DegToRad(9.0)};
  int carried_calls = 0, scaled = 0;
  for (int k = 0; k < 40000; ++k) {
    sigma += rng.Uniform(0.0, 0.03);
    const double roll = 0.05 * std::sin(1e-3 * k);
    if (k % 10 == 0) {
      d.delta_d += rng.Uniform(-2e-3, 2e-3);
      d.delta_r += rng.Uniform(-2e-3, 2e-3);
    }
    if (k % 5000 == 2500) d = {rng.Uniform(-0.3, 0.3), rng.Uniform(-0.3, 0.3)};  // a new leg
    const bool unreachable = k == 30000;
    const Deflection req = unreachable ? ToDeflection({DegToRad(55), 2.2}) : d;
    const ThrustAxisTrig axis = PrepareThrustAxis(req);
    const IkResult a = SolvePreparedThrustIk(m, axis, sigma, roll, &prev_direct);
    const IkResult b = SolvePreparedThrustIk(m, axis, sigma, roll, &prev_carried, &carry);
    ASSERT_EQ(a.status, b.status) << "tick " << k;
    if (b.status != IkStatus::kOk) ++scaled;
    if (carry.age > 0) ++carried_calls;
    worst = std::max(worst, (a.theta - b.theta).cwiseAbs().maxCoeff());
    prev_direct = a.theta;
    prev_carried = b.theta;
  }
  EXPECT_GT(sigma, 20.0 * kPi);  // more than ten duct turns
  EXPECT_EQ(scaled, 1);
  EXPECT_GT(carried_calls, 35000);
  EXPECT_LT(worst, 5e-13);  // measured 1.1e-13: a few ulps of joint angles of ~100 rad
}

TEST(WristIk, NonFiniteInputGivesUnreachableAndNoNan) {
  const WristModel m = DefaultWrist();
  Mat3 R = Mat3::Identity();
  R(0, 0) = NAN;
  const IkResult r = SolveIk(m, R);
  EXPECT_EQ(r.status, IkStatus::kUnreachable);
  EXPECT_TRUE(r.theta.allFinite());
  const IkResult t = SolveThrustIk(m, {NAN, 0.0}, 0.0, 0.0);
  EXPECT_EQ(t.status, IkStatus::kUnreachable);
  EXPECT_TRUE(t.theta.allFinite());
}

TEST(WristIk, AtAndNearTheWorkspaceBoundaryNothingIsNan) {
  const WristModel m = DefaultWrist();
  // At ε = α1 along a leg's azimuth that leg is exactly on the serial boundary (math.md §3.6).
  for (double tilt : {DegToRad(45) - 1e-9, DegToRad(45), DegToRad(45) + 1e-9}) {
    for (double b : {0.0, 1e-9, kPi / 3, 2 * kPi / 3}) {
      const Mat3 R = TiltTorsion(b, tilt, 0.0);
      const IkResult r = SolveIk(m, R);
      ASSERT_TRUE(r.theta.allFinite());
      EXPECT_NE(r.status, IkStatus::kUnreachable);
      const FkResult fk = SolveFk(m, r.theta);
      EXPECT_TRUE(fk.R_sp.allFinite());
      const SingularityMeasures sm = CalcSingularity(m, r.theta, fk.R_sp);
      EXPECT_TRUE(std::isfinite(sm.serial) && std::isfinite(sm.parallel) && std::isfinite(sm.inv_cond));
    }
  }
}

TEST(WristIk, NaiveCommonModeDuctRotationSwingsTheThrustAxisByTheClosedFormAngle) {
  // math.md §3.4 item 1: adding c to all motors precesses the axis; the angle between the axes is
  // 2 asin(sin ε sin(c/2)) (chord on the unit sphere); the exact command (D2) keeps it fixed.
  const WristModel m = DefaultWrist();
  const double eps = DegToRad(25), a = 0.3, c = DegToRad(90);
  const Deflection d = ToDeflection({eps, a});
  const Vec3 naive = SolveThrustIk(m, d, 0.0, 0.0).theta + Vec3::Constant(c);
  const Vec3 t_cmd = ThrustAxisBody(d);
  const Vec3 t_naive = ThrustAxisBody(SolveFk(m, naive).deflection);
  const double swing = std::acos(std::clamp(t_cmd.dot(t_naive), -1.0, 1.0));
  EXPECT_NEAR(swing, 2.0 * std::asin(std::sin(eps) * std::sin(c / 2)), 1e-9);
  EXPECT_GT(RadToDeg(swing), 34.0);
  const Vec3 exact = SolveThrustIk(m, d, c, 0.0).theta;
  EXPECT_LT((ThrustAxisBody(SolveFk(m, exact).deflection) - t_cmd).norm(), 1e-9);
}

TEST(WristIk, MotorWobbleAtFixedThrustMatchesTheDesignNotes) {
  // math.md §3.4: peak-to-peak of θ_i − σ over one duct turn is 10°, 20°, 43°, 57°, 91° at
  // ε = 5°, 10°, 20°, 25°, 35°; each motor advances exactly 2π per duct turn.
  const WristModel m = DefaultWrist();
  const std::vector<std::pair<double, double>> table{{5, 10}, {10, 20}, {20, 43}, {25, 57}, {35, 91}};
  for (auto [tilt_deg, wobble_deg] : table) {
    const Deflection d = ToDeflection({DegToRad(tilt_deg), 0.4});
    double lo = 1e9, hi = -1e9;
    Vec3 prev = SolveThrustIk(m, d, 0.0, 0.0).theta;
    const Vec3 start = prev;
    constexpr int kN = 1440;
    for (int k = 1; k <= kN; ++k) {
      const double sigma = kTwoPi * k / kN;
      const IkResult r = SolveThrustIk(m, d, sigma, 0.0, &prev);
      prev = r.theta;
      lo = std::min(lo, r.theta[0] - sigma);
      hi = std::max(hi, r.theta[0] - sigma);
    }
    EXPECT_NEAR(RadToDeg(hi - lo), wobble_deg, 0.6) << tilt_deg;
    EXPECT_LT((prev - start - Vec3::Constant(kTwoPi)).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(WristIk, TheRollTermIsACommonModeOffsetAndRotatesTheThrustAboutTheHullAxis) {
  const WristModel m = DefaultWrist();
  const Deflection d{DegToRad(10), DegToRad(-15)};
  const double sigma = 1.1, roll = DegToRad(12);
  const IkResult with_roll = SolveThrustIk(m, d, sigma, roll);
  const IkResult level = SolveThrustIk(m, d, sigma, 0.0);
  EXPECT_LT((with_roll.theta - (level.theta - Vec3::Constant(roll))).cwiseAbs().maxCoeff(), 1e-12);
  const FkResult fk = SolveFk(m, with_roll.theta);
  // t_s = Rz(−ϑ) t_L, i.e. t_b = Rx(−ϑ) t_b,L (math.md §3.4 item 3).
  EXPECT_LT((ThrustAxisBody(fk.deflection) - Rx(-roll) * ThrustAxisBody(d)).norm(), 1e-9);
  EXPECT_NEAR(fk.duct_angle, sigma - roll, 1e-9);
}

}  // namespace
}  // namespace swan
