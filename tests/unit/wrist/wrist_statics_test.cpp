// Jacobian, statics and singularity measures (math.md §3.5, §3.6).
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "swan/common/rotation.hpp"
#include "swan/wrist/wrist.hpp"
#include "unit/wrist/wrist_test_util.hpp"

namespace swan {
namespace {

using test::DefaultWrist;
using test::RandomPose;
using test::Sampler;

WristModel Geometry(double a1_deg, double a2_deg, double tilt_max_deg = 35) {
  WristParams p;
  p.alpha1 = DegToRad(a1_deg);
  p.alpha2 = DegToRad(a2_deg);
  p.tilt_max = DegToRad(tilt_max_deg);
  return WristModel::Build(p);
}

struct Minima {
  double z1{1e9}, z2{1e9}, inv_cond{1e9};
};

// Minimum of each index over ε ∈ [0, eps_max] and all relative azimuths (the torsion only adds a
// common rotation, which leaves every index unchanged).
Minima ScanMinima(const WristModel& m, double eps_max_deg, int n_eps = 36, int n_az = 360) {
  Minima out;
  for (int i = 0; i <= n_eps; ++i) {
    const double e = DegToRad(eps_max_deg) * i / n_eps;
    for (int j = 0; j < n_az; ++j) {
      const Mat3 R = TiltTorsion(kTwoPi * j / n_az, e, 0.0);
      const IkResult ik = SolveIk(m, R);
      const SingularityMeasures s = CalcSingularity(m, ik.theta, R);
      out.z1 = std::min(out.z1, s.serial);
      out.z2 = std::min(out.z2, s.parallel);
      out.inv_cond = std::min(out.inv_cond, s.inv_cond);
    }
  }
  return out;
}

TEST(WristJacobian, AtHomeTheRowsAndSingularValuesMatchTheClosedForm) {
  for (double a1 : {40.0, 45.0, 50.0}) {
    const WristModel m = Geometry(a1, 90, 30);
    const Mat3 J = CalcJacobian(m, m.theta_home(), Mat3::Identity());
    const double cot = 1.0 / std::tan(m.params().alpha1);
    for (int i = 0; i < 3; ++i) {
      const double eta = m.eta()[static_cast<std::size_t>(i)];
      EXPECT_NEAR(J(i, 0), cot * std::sin(eta), 1e-14);
      EXPECT_NEAR(J(i, 1), -cot * std::cos(eta), 1e-14);
      EXPECT_NEAR(J(i, 2), 1.0, 1e-14);
    }
    const Vec3 sv = Eigen::JacobiSVD<Mat3>(J).singularValues();
    const double a = std::sqrt(1.5) * cot, b = std::sqrt(3.0);
    std::array<double, 3> want{a, a, b};
    std::sort(want.begin(), want.end(), std::greater<>());
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(sv[i], want[static_cast<std::size_t>(i)], 1e-12);
    // 1/κ comes from closed-form eigenvalues of JᵀJ, which keep about half the digits at the
    // double root of the home pose: 1e-8 is the method's accuracy, not slack.
    EXPECT_NEAR(CalcSingularity(m, m.theta_home(), Mat3::Identity()).inv_cond, sv[2] / sv[0], 1e-8);
  }
  const WristModel m = DefaultWrist();
  EXPECT_NEAR(CalcSingularity(m, m.theta_home(), Mat3::Identity()).inv_cond, 1.0 / std::sqrt(2.0), 1e-8);
  // Away from double roots the closed form agrees with an SVD to near machine precision.
  const Mat3 R = TiltTorsion(0.4, DegToRad(30), 1.0);
  const Vec3 th = SolveIk(m, R).theta;
  const Vec3 sv = Eigen::JacobiSVD<Mat3>(CalcJacobian(m, th, R)).singularValues();
  EXPECT_NEAR(CalcSingularity(m, th, R).inv_cond, sv[2] / sv[0], 1e-12);
}

TEST(WristJacobian, MatchesCentralFiniteDifferencesOfTheClosedFormIk) {
  const WristModel m = DefaultWrist();
  Sampler s(42);
  const double h = 1e-6;
  double worst = 0.0;
  for (int k = 0; k < 300; ++k) {
    const auto [R, theta] = RandomPose(m, s);
    const Mat3 J = CalcJacobian(m, theta, R);
    for (int c = 0; c < 3; ++c) {
      const Vec3 e = Vec3::Unit(c);
      // ω is in {s}: left perturbation R ← exp([ω dt]×) R.
      const Vec3 tp = SolveIk(m, ExpSo3(h * e) * R, &theta).theta;
      const Vec3 tm = SolveIk(m, ExpSo3(-h * e) * R, &theta).theta;
      worst = std::max(worst, ((tp - tm) / (2 * h) - J.col(c)).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst, 1e-8);
}

TEST(WristJacobian, APureSpinAboutTheHullAxisDrivesAllMotorsAtTheSameRate) {
  const WristModel m = DefaultWrist();
  Sampler s(8);
  for (int k = 0; k < 100; ++k) {
    const auto [R, theta] = RandomPose(m, s);
    EXPECT_LT((CalcJacobian(m, theta, R) * Vec3::UnitZ() - Vec3::Ones()).cwiseAbs().maxCoeff(), 1e-12);
    // ... so a torsional load Q about z_s is shared: Σ τ_i = Q (Q/3 each at home).
    EXPECT_NEAR(CalcJointTorques(m, theta, R, Vec3(0, 0, 2.0)).sum(), 2.0, 1e-12);
  }
  const Vec3 tau_home = CalcJointTorques(m, m.theta_home(), Mat3::Identity(), Vec3(0, 0, 3.0));
  EXPECT_LT((tau_home - Vec3::Ones()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(WristStatics, JointTorquesSatisfyVirtualWork) {
  // τ·θ̇ = m·ω for every ω, with θ̇ = J ω (massless legs).
  const WristModel m = DefaultWrist();
  Sampler s(99);
  for (int k = 0; k < 300; ++k) {
    const auto [R, theta] = RandomPose(m, s);
    const Vec3 moment(s.Uniform(-5, 5), s.Uniform(-5, 5), s.Uniform(-5, 5));
    const Vec3 omega(s.Uniform(-2, 2), s.Uniform(-2, 2), s.Uniform(-2, 2));
    const Vec3 tau = CalcJointTorques(m, theta, R, moment);
    const Vec3 theta_dot = CalcJacobian(m, theta, R) * omega;
    EXPECT_NEAR(tau.dot(theta_dot), moment.dot(omega), 1e-11 * (1 + std::fabs(moment.dot(omega))));
  }
}

TEST(WristSingularity, TheDefaultGeometryMeetsTheScanOfMathMd) {
  // math.md §3.6 table, 45°/90°, ε ≤ 35°: min z1 0.585, min z2 0.854, min 1/κ 0.478.
  const Minima mins = ScanMinima(DefaultWrist(), 35);
  EXPECT_NEAR(mins.z1, 0.585, 0.002);
  EXPECT_NEAR(mins.z2, 0.854, 0.002);
  EXPECT_NEAR(mins.inv_cond, 0.478, 0.002);
}

TEST(WristSingularity, OtherGeometriesMatchTheTableOfMathMd) {
  struct Row {
    double a1, a2, z1, z2, inv_cond;
  };
  for (const Row& r :
       {Row{40, 90, 0.451, 0.885, 0.425}, Row{50, 90, 0.663, 0.752, 0.424}, Row{60, 90, 0.749, 0.441, 0.239}}) {
    const Minima mins = ScanMinima(Geometry(r.a1, r.a2), 35);
    EXPECT_NEAR(mins.z1, r.z1, 0.003) << r.a1;
    EXPECT_NEAR(mins.z2, r.z2, 0.003) << r.a1;
    EXPECT_NEAR(mins.inv_cond, r.inv_cond, 0.003) << r.a1;
  }
}

TEST(WristSingularity, InverseConditionFallsWithTiltAsInMathMd) {
  // 1/κ minimum over torsions: 0.65 at 10°, 0.61 at 20°, 0.575 at 25°, 0.53 at 30°, 0.38 at 40°,
  // 0.19 at 44°.
  const WristModel m = DefaultWrist();
  for (auto [eps, want] :
       {std::pair{10.0, 0.65}, {20.0, 0.61}, {25.0, 0.575}, {30.0, 0.53}, {40.0, 0.38}, {44.0, 0.19}}) {
    double lo = 1e9;
    for (int j = 0; j < 720; ++j) {
      const Mat3 R = TiltTorsion(kTwoPi * j / 720, DegToRad(eps), 0.0);
      // Beyond the IK policy floor use the raw closed form: the index itself is what is checked.
      Vec3 theta;
      for (int i = 0; i < 3; ++i) {
        const Vec3 v = DistalAxis(m, i, R);
        const double A = m.sin_a1() * v.x(), B = m.sin_a1() * v.y(), C = m.cos_a1() * v.z() - m.cos_a2();
        theta[i] = std::atan2(B, A) + std::acos(-C / std::hypot(A, B));
      }
      lo = std::min(lo, CalcSingularity(m, theta, R).inv_cond);
    }
    EXPECT_NEAR(lo, want, 0.012) << eps;
  }
}

TEST(WristSingularity, AtTheSerialBoundaryTheIndicesVanishWithoutNan) {
  // ε = α1 along leg 1's azimuth puts leg 1 exactly on its boundary (v_1z = −sin α1).
  const WristModel m = DefaultWrist();
  const Mat3 R = TiltTorsion(0.0, DegToRad(45), 0.0);
  Vec3 theta;
  for (int i = 0; i < 3; ++i) {
    const Vec3 v = DistalAxis(m, i, R);
    const double A = m.sin_a1() * v.x(), B = m.sin_a1() * v.y();
    const double C = m.cos_a1() * v.z() - m.cos_a2();
    theta[i] = std::atan2(B, A) + std::acos(std::clamp(-C / std::hypot(A, B), -1.0, 1.0));
  }
  const SingularityMeasures s = CalcSingularity(m, theta, R);
  EXPECT_TRUE(std::isfinite(s.serial) && std::isfinite(s.parallel) && std::isfinite(s.inv_cond));
  EXPECT_LT(s.serial, 1e-6);
  EXPECT_LT(s.inv_cond, 1e-5);
  EXPECT_GT(s.parallel, 0.5);
  EXPECT_TRUE(IsReachable(m, TiltTorsion(0.0, DegToRad(45) - 1e-9, 0.0)));
  EXPECT_FALSE(IsReachable(m, TiltTorsion(0.0, DegToRad(45) + 1e-9, 0.0)));
}

}  // namespace
}  // namespace swan
