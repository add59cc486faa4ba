// Thrust wrench signs and the propeller model (math.md §1.4, §4.1).
#include <gtest/gtest.h>

#include <cmath>

#include "swan/common/rotation.hpp"
#include "swan/wrist/thrust.hpp"
#include "unit/wrist/wrist_test_util.hpp"

namespace swan {
namespace {

constexpr double kArm = 0.6;

TEST(ThrustWrench, MomentIsTheCrossProductOfTheAftApplicationPointWithTheForce) {
  test::Sampler s(1);
  for (int k = 0; k < 100; ++k) {
    const Deflection d{s.Uniform(-0.6, 0.6), s.Uniform(-0.6, 0.6)};
    const double T = s.Uniform(-100, 100);
    const Vec3 F = ThrustForceBody(T, d);
    EXPECT_NEAR(F.norm(), std::fabs(T), 1e-12);
    const Vec3 r_P(-kArm, 0, 0);
    EXPECT_LT((ThrustMomentBody(T, d, kArm) - r_P.cross(F)).norm(), 1e-12);
    // math.md §1.4: M_y = +l T cos δd sin δr, M_z = −l T sin δd.
    const Vec3 M = ThrustMomentBody(T, d, kArm);
    EXPECT_NEAR(M.x(), 0.0, 1e-15);
    EXPECT_NEAR(M.y(), kArm * T * std::cos(d.delta_d) * std::sin(d.delta_r), 1e-12);
    EXPECT_NEAR(M.z(), -kArm * T * std::sin(d.delta_d), 1e-12);
  }
}

TEST(ThrustWrench, SignTableForwardAndReverseThrust) {
  // T > 0: δr > 0 gives M_y > 0 (turn left, φ up); δd < 0 gives M_z > 0 (nose up, ψ up).
  const double r = DegToRad(10);
  EXPECT_GT(ThrustMomentBody(50, {0, +r}, kArm).y(), 0.0);
  EXPECT_LT(ThrustMomentBody(50, {0, -r}, kArm).y(), 0.0);
  EXPECT_GT(ThrustMomentBody(50, {-r, 0}, kArm).z(), 0.0);
  EXPECT_LT(ThrustMomentBody(50, {+r, 0}, kArm).z(), 0.0);
  // T < 0: both flip.
  EXPECT_LT(ThrustMomentBody(-50, {0, +r}, kArm).y(), 0.0);
  EXPECT_LT(ThrustMomentBody(-50, {-r, 0}, kArm).z(), 0.0);
  // A pure δr produces no pitch moment and a pure δd no yaw moment.
  EXPECT_NEAR(ThrustMomentBody(50, {0, r}, kArm).z(), 0.0, 1e-15);
  EXPECT_NEAR(ThrustMomentBody(50, {r, 0}, kArm).y(), 0.0, 1e-15);
}

TEST(ThrustWrench, AnUntiltedThrustPushesAlongTheHullWithoutMoment) {
  const Vec3 F = ThrustForceBody(30, {});
  EXPECT_LT((F - Vec3(30, 0, 0)).norm(), 1e-15);
  EXPECT_LT(ThrustMomentBody(30, {}, kArm).norm(), 1e-15);
}

TEST(Propeller, SpeedForThrustInvertsTheThrustCurveWithSign) {
  const PropellerCoefficients c;
  for (double n = -25; n <= 25; n += 0.37) {
    EXPECT_NEAR(PropellerSpeedForThrust(c, PropellerThrust(c, n)), n, 1e-12);
  }
  EXPECT_EQ(PropellerSpeedForThrust(c, 0.0), 0.0);
  EXPECT_LT(PropellerSpeedForThrust(c, -10.0), 0.0);
  EXPECT_EQ(PropellerSpeedForThrust(PropellerCoefficients{0.0, 0.2, 0.15, 0.015}, 10.0), 0.0);
}

TEST(Propeller, FullThrustNumbersMatchMathMd) {
  // math.md §4.1: T = 100 N → n = 20.2 rev/s, Q = 2.0 N·m; cruise T = 25 N → n = 10.1 rev/s.
  const PropellerCoefficients c;
  const double n = PropellerSpeedForThrust(c, 100.0);
  EXPECT_NEAR(n, 20.2, 0.05);
  EXPECT_NEAR(PropellerTorque(c, n), 2.0, 0.03);
  EXPECT_NEAR(PropellerSpeedForThrust(c, 25.0), 10.1, 0.05);
  // Q/T = D K_Q / K_T independent of n.
  EXPECT_NEAR(PropellerTorque(c, 7.0) / PropellerThrust(c, 7.0), 0.2 * 0.015 / 0.15, 1e-15);
  EXPECT_LT(PropellerTorque(c, -7.0), 0.0);
}

}  // namespace
}  // namespace swan
