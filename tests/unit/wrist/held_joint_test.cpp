// One joint held (math.md §3.4.1): SolveDuctForHeldJoint against a brute-force scan of the closure
// equation, and the pose its joint angles give (forward kinematics) against the requested axis.
#include <gtest/gtest.h>

#include <cmath>

#include "swan/common/angles.hpp"
#include "swan/wrist/thrust.hpp"
#include "swan/wrist/wrist.hpp"

namespace swan {
namespace {

/// The command's angle of `leg` at duct angle σ, minus the held angle (the closure residual).
double Closure(const WristModel& m, const Deflection& d, double roll, int leg, double held, double sigma) {
  return SolveThrustIk(m, d, sigma, roll).theta[leg] - held;
}

TEST(HeldJoint, TheDuctAngleMatchesABruteForceScanAndThePosePointsTheRequestedAxis) {
  const WristModel m = WristModel::Build(WristParams{});
  int cases = 0;
  for (int leg = 0; leg < 3; ++leg) {
    for (const double held_offset : {-2.5, -0.7, 0.0, 0.4, 3.0, 9.0}) {  // multi-turn angles too
      for (const double tilt_deg : {0.0, 10.0, 25.0, 34.9}) {
        for (const double az_deg : {0.0, 70.0, 160.0, 250.0}) {
          for (const double roll_deg : {-8.0, 0.0, 5.0}) {
            const Deflection d = ToDeflection({DegToRad(tilt_deg), DegToRad(az_deg)});
            const double roll = DegToRad(roll_deg);
            const double held = m.theta_home()[leg] + held_offset;
            const HeldJointDuct h = SolveDuctForHeldJoint(m, d, roll, leg, held, 0.0);
            ASSERT_TRUE(h.ok) << leg << " " << held_offset << " " << tilt_deg << " " << az_deg;
            EXPECT_LT(std::abs(h.residual), 1e-9);
            EXPECT_NEAR(h.theta[leg], held, 1e-9);
            // Brute force: the sign changes of the closure on a fine grid over the bracket; the
            // solver's σ must be one of them (within a grid step).
            const double sigma0 = held - m.theta_home()[leg] + roll;
            const int n = 8000;
            const double step = 4.0 * kPi / n;
            double best = 1e9;
            double g_prev = Closure(m, d, roll, leg, held, sigma0 - 2.0 * kPi);
            for (int k = 1; k <= n; ++k) {
              const double s = sigma0 - 2.0 * kPi + k * step;
              const double g = Closure(m, d, roll, leg, held, s);
              if ((g_prev < 0.0) != (g < 0.0)) best = std::min(best, std::abs(s - 0.5 * step - h.duct_angle));
              g_prev = g;
            }
            EXPECT_LT(best, step) << "no sign change of the closure near the solver's root";
            // The pose of those joint angles points the thrust where it was asked: the roll-free
            // request turned into body axes by the roll.
            const FkResult fk = SolveFk(m, h.theta);
            ASSERT_NE(fk.status, FkStatus::kNotConverged);
            const Vec3 want = RollFreeAxisToBody(ThrustAxisBody(d), std::cos(roll), std::sin(roll));
            EXPECT_LT((FkThrustAxisBody(fk.R_sp) - want).norm(), 1e-8);
            ++cases;
          }
        }
      }
    }
  }
  EXPECT_EQ(cases, 3 * 6 * 4 * 4 * 3);
}

TEST(HeldJoint, BadInputsGiveNoSolution) {
  const WristModel m = WristModel::Build(WristParams{});
  EXPECT_FALSE(SolveDuctForHeldJoint(m, {0.1, 0.0}, 0.0, 3, 0.0, 0.0).ok);
  EXPECT_FALSE(SolveDuctForHeldJoint(m, {0.1, 0.0}, 0.0, 0, NAN, 0.0).ok);
  EXPECT_FALSE(SolveDuctForHeldJoint(m, {NAN, 0.0}, 0.0, 0, 0.0, 0.0).ok);
}

}  // namespace
}  // namespace swan
