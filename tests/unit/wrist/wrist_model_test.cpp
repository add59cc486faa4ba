// WristModel::Build validation, workspace and the thrust-direction parametrisations
// (math.md §1.4, §3.2, §3.6).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "swan/common/error.hpp"
#include "swan/common/rotation.hpp"
#include "swan/wrist/wrist.hpp"
#include "unit/wrist/wrist_test_util.hpp"

namespace swan {
namespace {

using test::Sampler;

// Builds and returns the violations (empty when the build succeeds).
std::vector<Violation> BuildErrors(const WristParams& p, const char* prefix = "wrist") {
  try {
    (void)WristModel::Build(p, prefix);
  } catch (const ConfigError& e) {
    return e.violations();
  }
  return {};
}

WristParams Geometry(double a1_deg, double a2_deg, double tilt_max_deg) {
  WristParams p;
  p.alpha1 = DegToRad(a1_deg);
  p.alpha2 = DegToRad(a2_deg);
  p.tilt_max = DegToRad(tilt_max_deg);
  return p;
}

// Brute force, independent of the model's scan: the smallest tilt over a fine azimuth grid at
// which IsReachable first fails, stepping the tilt by 1e-4 rad.
double BruteForceWorkspace(const WristModel& m) {
  double worst = kPi / 2;
  for (int j = 0; j < 720; ++j) {
    const double b = kTwoPi * j / 720;
    for (double e = 0.0; e < worst; e += 1e-4) {
      if (!IsReachable(m, TiltTorsion(b, e, 0.0))) {
        worst = std::min(worst, e);
        break;
      }
    }
  }
  return worst;
}

TEST(WristModel, TheDefaultGeometryBuildsWithTheWorkspaceOfMathMd) {
  const WristModel m = WristModel::Build(WristParams{});
  EXPECT_NEAR(m.sin_a1(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(m.cos_a2(), 0.0, 1e-15);
  // α2 = 90°: the full-torsion workspace is exactly ε < α1 (math.md §3.6).
  EXPECT_NEAR(m.tilt_workspace(), DegToRad(45), 1e-9);
  EXPECT_GT(m.tilt_usable(), m.params().tilt_max);
  EXPECT_LT(m.tilt_usable(), m.tilt_workspace());
  EXPECT_NEAR(m.tilt_limit(), DegToRad(35), 1e-15);
  EXPECT_LT(m.home_b_sign(), 0.0);
}

TEST(WristModel, TheWorkspaceEqualsAlpha1ForOtherRightAngleDistalArcs) {
  for (double a1 : {40.0, 50.0, 60.0}) {
    const WristModel m = WristModel::Build(Geometry(a1, 90, 30));
    EXPECT_NEAR(m.tilt_workspace(), DegToRad(a1), 1e-9) << a1;
  }
}

TEST(WristModel, TheWorkspaceOfANonRightAngleGeometryAgreesWithABruteForceScan) {
  for (auto [a1, a2] : {std::pair{50.0, 75.0}, std::pair{45.0, 100.0}, std::pair{60.0, 80.0}}) {
    const WristModel m = WristModel::Build(Geometry(a1, a2, 5));
    EXPECT_NEAR(m.tilt_workspace(), BruteForceWorkspace(m), 2e-4) << a1 << "/" << a2;
  }
}

TEST(WristModel, ATiltLimitAtOrBeyondAlpha1IsRejectedNamingTheKey) {
  for (double tilt : {45.0, 50.0}) {
    const auto v = BuildErrors(Geometry(45, 90, tilt));
    ASSERT_EQ(v.size(), 1u);
    EXPECT_EQ(v[0].key, "wrist.tilt_max_deg");
    EXPECT_EQ(v[0].value, std::to_string(static_cast<int>(tilt)));
    EXPECT_NE(v[0].allowed.find("must be <="), std::string::npos) << v[0].allowed;
  }
}

TEST(WristModel, ATiltLimitWhereTheSingularityPolicyFailsIsRejected) {
  // 35.26°/90°: isotropic at home but z1 drops to 0.113 within 35° (math.md §3.6 table).
  const auto v = BuildErrors(Geometry(35.26, 90, 35));
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].key, "wrist.tilt_max_deg");
  // The same geometry is fine with a small enough limit.
  EXPECT_TRUE(BuildErrors(Geometry(35.26, 90, 10)).empty());
}

TEST(WristModel, ArcsThatCannotReachHomeAreRejectedNamingAlpha2) {
  // |cos α2| must be < sin α1: for α1 = 45° that means 45° < α2 < 135°.
  for (double a2 : {30.0, 45.0, 135.0, 150.0}) {
    const auto v = BuildErrors(Geometry(45, a2, 10), "scenario.wrist");
    ASSERT_EQ(v.size(), 1u) << a2;
    EXPECT_EQ(v[0].key, "scenario.wrist.alpha2_deg");
    EXPECT_NE(v[0].allowed.find("home"), std::string::npos);
  }
  EXPECT_TRUE(BuildErrors(Geometry(45, 60, 1)).empty());
  // Just inside the home condition the legs close but sit next to the serial boundary.
  const auto near = BuildErrors(Geometry(45, 46, 1));
  ASSERT_EQ(near.size(), 1u);
  EXPECT_EQ(near[0].key, "wrist.alpha2_deg");
  EXPECT_NE(near[0].allowed.find("singularity policy"), std::string::npos);
}

TEST(WristModel, ABranchOtherThanPlusOrMinusOneAndNonFiniteAnglesAreAllReported) {
  WristParams p;
  p.branch = 0;
  p.alpha1 = NAN;
  const auto v = BuildErrors(p);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].key, "wrist.alpha1_deg");
  EXPECT_EQ(v[1].key, "wrist.branch");
}

TEST(WristModel, ABoxWhoseCornerLeavesTheUsableWorkspaceIsRejected) {
  WristParams p;
  p.limit = TiltLimitKind::kBox;
  p.delta_d_max = p.delta_r_max = DegToRad(33);  // corner tilt 45.6°
  const auto v = BuildErrors(p);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].key, "wrist.delta_d_max_deg");
  p.delta_d_max = p.delta_r_max = DegToRad(25);  // the paper's box: corner 34.8°
  const WristModel m = WristModel::Build(p);
  EXPECT_NEAR(RadToDeg(m.tilt_limit()), 34.78, 0.01);
}

TEST(WristModel, TheMinusBranchHasMirroredHomeAngles) {
  WristParams p;
  p.branch = -1;
  const WristModel m = WristModel::Build(p);
  EXPECT_NEAR(RadToDeg(m.theta_home()[0]), -90.0, 1e-12);
  EXPECT_GT(m.home_b_sign(), 0.0);
  const Mat3 R = TiltTorsion(0.3, DegToRad(20), 0.5);
  const IkResult ik = SolveIk(m, R);
  ASSERT_EQ(ik.status, IkStatus::kOk);
  const FkResult fk = SolveFk(m, ik.theta);
  ASSERT_EQ(fk.status, FkStatus::kOk);
  EXPECT_LT(test::RotationDistance(fk.R_sp, R), 1e-9);
}

// ---- parametrisations -------------------------------------------------------------------------

TEST(WristFrames, ThrustAxisInBodyAxesIsTheWristAxisPermuted) {
  // t_b = R_bs t_s with R_bs = [0 0 1; 1 0 0; 0 1 0] (math.md §1.4).
  Mat3 R_bs;
  R_bs << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  Sampler s(3);
  for (int k = 0; k < 100; ++k) {
    const TiltAzimuth ta{s.Uniform(0, 1.5), s.Uniform(-kPi, kPi)};
    const Vec3 t_s = TiltTorsion(ta.azimuth, ta.tilt, s.Uniform(-3, 3)).col(2);
    const Deflection d = ToDeflection(ta);
    EXPECT_LT((ThrustAxisBody(d) - R_bs * t_s).norm(), 1e-14);
    const TiltAzimuth back = ToTiltAzimuth(d);
    EXPECT_NEAR(back.tilt, ta.tilt, 1e-12);
    EXPECT_NEAR(WrapPi(back.azimuth - ta.azimuth), 0.0, 1e-12);
    const Deflection d2 = DeflectionFromAxisBody(3.0 * ThrustAxisBody(d));
    EXPECT_NEAR(d2.delta_d, d.delta_d, 1e-12);
    EXPECT_NEAR(d2.delta_r, d.delta_r, 1e-12);
  }
  // Paper eq. (1) signs: δd > 0 tilts towards +y_b (up), δr > 0 towards +z_b (starboard).
  EXPECT_GT(ThrustAxisBody({0.2, 0.0}).y(), 0.0);
  EXPECT_GT(ThrustAxisBody({0.0, 0.2}).z(), 0.0);
  EXPECT_NEAR(ToTiltAzimuth({0.2, 0.0}).azimuth, 0.0, 1e-15);      // x_s = y_b
  EXPECT_NEAR(ToTiltAzimuth({0.0, 0.2}).azimuth, kPi / 2, 1e-15);  // y_s = z_b
}

TEST(WristFrames, TiltTorsionRoundTripsAndMatchesTheZyzExtraction) {
  Sampler s(4);
  for (int k = 0; k < 300; ++k) {
    const double a = s.Uniform(-kPi, kPi), e = s.Uniform(1e-3, 2.5), sg = s.Uniform(-kPi, kPi);
    const Mat3 R = TiltTorsion(a, e, sg);
    EXPECT_LT((R - Rz(a) * Ry(e) * Rz(sg - a)).cwiseAbs().maxCoeff(), 1e-14);
    const TiltTorsionAngles t = ToTiltTorsion(R);
    EXPECT_NEAR(t.tilt, e, 1e-12);
    EXPECT_NEAR(WrapPi(t.azimuth - a), 0.0, 1e-11);
    EXPECT_NEAR(WrapPi(t.torsion - sg), 0.0, 1e-11);
    // math.md §3.2 extraction σ = a + atan2(R32, −R31).
    const double sigma_zyz = std::atan2(R(1, 2), R(0, 2)) + std::atan2(R(2, 1), -R(2, 0));
    EXPECT_NEAR(WrapPi(t.torsion - sigma_zyz), 0.0, 1e-11);
  }
}

TEST(WristFrames, TorsionIsExactAtAndNearZeroTilt) {
  for (double e : {0.0, 1e-15, 1e-10, 1e-8, 1e-6}) {
    const TiltTorsionAngles t = ToTiltTorsion(TiltTorsion(1.0, e, 2.5));
    EXPECT_NEAR(t.torsion, 2.5, 1e-14) << e;
    EXPECT_NEAR(t.tilt, e, 1e-15);
  }
  EXPECT_EQ(ToTiltTorsion(Rz(0.7)).azimuth, 0.0);
}

TEST(WristLimits, TheConeClampKeepsTheAzimuthAndTheBoxClampsEachAngle) {
  const WristModel cone = WristModel::Build(WristParams{});
  LimitStatus st{};
  const Deflection req = ToDeflection({DegToRad(50), 1.2});
  const Deflection out = ApplyTiltLimit(cone, req, &st);
  EXPECT_EQ(st, LimitStatus::kClamped);
  EXPECT_NEAR(ToTiltAzimuth(out).tilt, DegToRad(35), 1e-12);
  EXPECT_NEAR(ToTiltAzimuth(out).azimuth, 1.2, 1e-12);
  const Deflection small{0.1, -0.2};
  const Deflection same = ApplyTiltLimit(cone, small, &st);
  EXPECT_EQ(st, LimitStatus::kInside);
  EXPECT_EQ(same.delta_d, small.delta_d);
  EXPECT_EQ(same.delta_r, small.delta_r);

  WristParams p;
  p.limit = TiltLimitKind::kBox;
  const WristModel box = WristModel::Build(p);
  const Deflection b = ApplyTiltLimit(box, {DegToRad(-40), DegToRad(10)}, &st);
  EXPECT_EQ(st, LimitStatus::kClamped);
  EXPECT_NEAR(b.delta_d, DegToRad(-25), 1e-15);
  EXPECT_NEAR(b.delta_r, DegToRad(10), 1e-15);
  (void)ApplyTiltLimit(box, {DegToRad(-20), DegToRad(10)}, nullptr);  // null status allowed
}

}  // namespace
}  // namespace swan
