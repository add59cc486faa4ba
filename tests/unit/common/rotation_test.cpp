#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "swan/common/angles.hpp"
#include "swan/common/rotation.hpp"

namespace swan {
namespace {

TEST(Rotation, BodyXAxisMatchesHeadingAndPitchFormula) {
  // math.md §1.3: x_b = (cos φ cos ψ, sin ψ, −sin φ cos ψ).
  const double phi = 0.7, psi = -0.3, th = 0.4;
  const Vec3 x_b = RotationFromEuler({phi, psi, th}).col(0);
  EXPECT_NEAR(x_b.x(), std::cos(phi) * std::cos(psi), 1e-15);
  EXPECT_NEAR(x_b.y(), std::sin(psi), 1e-15);
  EXPECT_NEAR(x_b.z(), -std::sin(phi) * std::cos(psi), 1e-15);
}

TEST(Rotation, CarriedEulerAnglesAgreeWithTheDirectExtraction) {
  // A tumbling attitude, integrated in 1 ms steps: the heading and the roll wrap through ±π, and
  // the pitch passes close to 90° (inside the 0.1 rad gimbal guard the carry falls back to the
  // direct extraction). Every carried call must match the direct one to a few ulps.
  EulerCarry carry;
  Quat q = Quat::Identity();
  const double dt = 1e-3;
  double worst = 0.0;
  int carried = 0, wraps = 0;
  double last_heading = 0.0, maxp = 0.0;
  for (int k = 0; k < 100000; ++k) {
    const double t = k * dt;
    const Vec3 w(2.0 + std::sin(0.3 * t), 1.3 * std::cos(0.21 * t), 3.0);  // body rates [rad/s]
    const Quat dq(Eigen::AngleAxisd(w.norm() * dt, w.normalized()));
    q = (q * dq).normalized();
    const Mat3 R = q.toRotationMatrix();
    const EulerAngles a = EulerFromRotation(R);
    const EulerAngles b = EulerFromRotation(R, carry);
    if (carry.age > 0) ++carried;
    if (std::abs(a.heading - last_heading) > kPi) ++wraps;
    last_heading = a.heading;
    maxp = std::max(maxp, std::abs(a.pitch));
    worst = std::max({worst, std::abs(WrapPi(a.heading - b.heading)), std::abs(a.pitch - b.pitch),
                      std::abs(WrapPi(a.roll - b.roll))});
    ASSERT_LE(b.heading, kPi);
    ASSERT_GT(b.heading, -kPi);
  }
  EXPECT_GT(wraps, 5);              // 8 heading wraps through ±π
  EXPECT_GT(maxp, DegToRad(89.0));  // reaches 89.7°: the gimbal guard is exercised
  EXPECT_GT(carried, 90000);        // 98 989 of 100 000 calls carried
  EXPECT_LT(worst, 1e-13);          // measured 9.8e-15
}

TEST(Rotation, EulerRoundTripsOverRandomAttitudes) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> a(-3.1, 3.1), b(-1.5, 1.5);
  for (int k = 0; k < 1000; ++k) {
    const EulerAngles e{a(rng), b(rng), a(rng)};
    const EulerAngles r = EulerFromRotation(RotationFromEuler(e));
    EXPECT_NEAR(WrapPi(r.heading - e.heading), 0.0, 1e-12);
    EXPECT_NEAR(r.pitch, e.pitch, 1e-12);
    EXPECT_NEAR(WrapPi(r.roll - e.roll), 0.0, 1e-12);
  }
}

TEST(Rotation, ExpSo3MatchesAngleAxisAndIsExactNearZero) {
  const Vec3 v(0.3, -0.2, 0.9);
  const Mat3 ref = Eigen::AngleAxisd(v.norm(), v.normalized()).toRotationMatrix();
  EXPECT_LT((ExpSo3(v) - ref).norm(), 1e-14);
  const Vec3 tiny(1e-9, -2e-9, 3e-9);
  EXPECT_LT((ExpSo3(tiny) - (Mat3::Identity() + Skew(tiny))).norm(), 1e-16);
}

TEST(Angles, WrapPiStaysInHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(WrapPi(kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapPi(-kPi), kPi);
  EXPECT_NEAR(WrapPi(3 * kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(UnwrapNear(0.1, 4 * kPi), 4 * kPi + 0.1, 1e-12);
  EXPECT_NEAR(WrapTwoPi(-0.1), kTwoPi - 0.1, 1e-12);
}

// The fast paths of WrapPi (in range, one turn out) give the very bits of the remainder()
// definition, so using them changed no result anywhere.
TEST(Angles, WrapPiFastPathsMatchRemainderBitwise) {
  auto reference = [](double a) {
    const double r = std::remainder(a, kTwoPi);
    return r <= -kPi ? r + kTwoPi : r;
  };
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wide(-40.0, 40.0);
  for (int k = 0; k < 200000; ++k) {
    const double a = wide(rng);
    ASSERT_EQ(WrapPi(a), reference(a)) << a;
  }
  for (double edge : {kPi, -kPi, 3.0 * kPi, -3.0 * kPi, std::nextafter(kPi, 10.0), std::nextafter(-kPi, -10.0),
                      std::nextafter(3.0 * kPi, 0.0), std::nextafter(3.0 * kPi, 20.0), 0.0, -0.0}) {
    EXPECT_EQ(WrapPi(edge), reference(edge)) << edge;
  }
}

}  // namespace
}  // namespace swan
