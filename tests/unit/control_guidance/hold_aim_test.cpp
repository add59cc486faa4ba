// The free-heading hold's aim with the hull's drag model (math.md §6.7): the force balance it
// solves checked with the plant's body-axis drag law written out here, the kite's closed form,
// still water and weathervaning as limits, and what the softening does.
#include <gtest/gtest.h>

#include <cmath>

#include "swan/common/angles.hpp"
#include "swan/common/rotation.hpp"
#include "swan/control/hold_aim.hpp"

namespace swan {
namespace {

constexpr double kD2x = 25.0;
constexpr double kD2y = 125.0;

// The hull's horizontal drag as the plant computes it: the flow through the water in body axes,
// X = −d2x u|u| along x_b and Z = −d2y w|w| along z_b, turned back to world axes.
Vec3 BodyAxisDrag(double heading, const Vec3& w_world) {
  const Mat3 r = RotationFromEuler({heading, 0.0, 0.0});
  const Vec3 w = r.transpose() * w_world;
  return r * Vec3(-kD2x * w.x() * std::abs(w.x()), 0.0, -kD2y * w.z() * std::abs(w.z()));
}

// The net force of a thrust T along the hull and the hull's drag.
Vec3 NetForce(double heading, double thrust, const Vec3& w) {
  return thrust * RotationFromEuler({heading, 0.0, 0.0}).col(0) + BodyAxisDrag(heading, w);
}

TEST(HullDragAim, InStillWaterTheHullPointsAlongTheForce) {
  for (double bearing : {-2.5, -1.0, 0.0, 0.7, 2.0, 3.0}) {
    const Vec3 f = 0.3 * Vec3(std::cos(bearing), 0.0, -std::sin(bearing));
    const double aim = HullDragAim(f, Vec3::Zero(), kD2x, kD2y, 0.04, bearing + 0.8);
    EXPECT_NEAR(WrapPi(aim - bearing), 0.0, 1e-8) << bearing;
    EXPECT_NEAR(HullAxialThrust(aim, f, Vec3::Zero(), kD2x), 0.3, 1e-8);
  }
}

TEST(HullDragAim, WithNoForceWantedTheHullTurnsIntoTheCurrent) {
  // At rest in a current c the vehicle moves through the water with w = −c: the nose goes up the
  // current, whatever the start, and the thrust balances the axial drag d2x c².
  for (double bearing : {-2.0, 0.3, 1.2}) {
    const Vec3 c = 0.15 * Vec3(std::cos(bearing), 0.0, -std::sin(bearing));
    const double upstream = WrapPi(bearing + kPi);
    const double aim = HullDragAim(Vec3::Zero(), -c, kD2x, kD2y, 0.04, upstream + 1.0);
    EXPECT_NEAR(WrapPi(aim - upstream), 0.0, 1e-8) << bearing;
    EXPECT_NEAR(HullAxialThrust(aim, Vec3::Zero(), -c, kD2x), kD2x * 0.15 * 0.15, 1e-9);
  }
}

TEST(HullDragAim, WithoutSofteningThrustAndDragGiveTheForceWanted) {
  const Vec3 c(0.12, 0.0, -0.05);
  for (const Vec3& f : {Vec3(0.2, 0.0, 0.1), Vec3(-0.1, 0.0, 0.3), Vec3(0.05, 0.0, -0.2), Vec3(-0.3, 0.0, -0.1)}) {
    const Vec3 w = Vec3(0.01, 0.0, 0.02) - c;  // moving a little over ground too
    const double guess = std::atan2(w.z() * -1.0, w.x());
    const double aim = HullDragAim(f, w, kD2x, kD2y, 0.0, guess);
    const double thrust = HullAxialThrust(aim, f, w, kD2x);
    EXPECT_GT(thrust, 0.0);
    EXPECT_LT((NetForce(aim, thrust, w) - f).norm(), 1e-8) << f.transpose();
  }
}

TEST(HullDragAim, APureSidewaysForceIsTheKitesClosedForm) {
  // Current c along X0, vehicle at rest (w = −c), force F across it (along −Z0, to port of the
  // upstream heading π). F cos β = d2y c² sin²β, so with k = d2y c² and x = sin²β:
  // k² x² + F² x − F² = 0.
  const double c = 0.12;
  const double k = kD2y * c * c;
  for (double force : {0.02, 0.1, 0.4, 1.0}) {
    const double x = (-force * force + std::sqrt(std::pow(force, 4) + 4.0 * k * k * force * force)) / (2.0 * k * k);
    const double beta = std::asin(std::sqrt(x));
    const double aim = HullDragAim(Vec3(0.0, 0.0, -force), Vec3(-c, 0.0, 0.0), kD2x, kD2y, 0.0, kPi);
    EXPECT_NEAR(std::abs(WrapPi(aim - kPi)), beta, 1e-8) << force;
    // ... turned so that the flow across the hull pushes it the way the force wants.
    const Mat3 r = RotationFromEuler({aim, 0.0, 0.0});
    const double across = (r.transpose() * Vec3(-c, 0.0, 0.0)).z();
    const Vec3 cross_drag = r * Vec3(0.0, 0.0, -kD2y * across * std::abs(across));
    EXPECT_GT(-cross_drag.z(), 0.0);
  }
}

TEST(HullDragAim, SofteningGivesLessOfASmallSidewaysForceAndAlmostAllOfALargeOne) {
  const double c = 0.12;
  const Vec3 w(-c, 0.0, 0.0);
  double previous = 0.0;
  for (double force : {0.01, 0.05, 0.2, 1.0}) {
    const double aim = HullDragAim(Vec3(0.0, 0.0, -force), w, kD2x, kD2y, 0.04, kPi);
    const double thrust = HullAxialThrust(aim, Vec3(0.0, 0.0, -force), w, kD2x);
    const double share = -NetForce(aim, thrust, w).z() / force;
    EXPECT_GT(share, previous) << force;
    EXPECT_LT(share, 1.0) << force;
    previous = share;
  }
  EXPECT_GT(previous, 0.9);
}

}  // namespace
}  // namespace swan
