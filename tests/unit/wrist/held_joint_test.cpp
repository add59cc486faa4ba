// One joint held (math.md §3.4.1): SolveDuctForHeldJoint against a brute-force scan of the closure
// equation, and the pose its joint angles give (forward kinematics) against the requested axis.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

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

/// Brute force: does some σ on a fine grid of the bracket give an IK that is not scaled back and
/// a sign change of the closure between two neighbouring such σ?
bool BruteForceReachable(const WristModel& m, const Deflection& d, double roll, int leg, double held) {
  const double sigma0 = held - m.theta_home()[leg] + roll;
  const int n = 4000;
  const double step = 4.0 * kPi / n;
  bool prev_ok = false;
  double g_prev = 0.0;
  for (int k = 0; k <= n; ++k) {
    const IkResult ik = SolveThrustIk(m, d, sigma0 - 2.0 * kPi + k * step, roll);
    const bool ok = ik.status == IkStatus::kOk;
    const double g = ik.theta[leg] - held;
    if (ok && prev_ok && (g_prev < 0.0) != (g < 0.0)) return true;
    prev_ok = ok;
    g_prev = g;
  }
  return false;
}

TEST(HeldJoint, TheReachableSetsBoundaryAgreesWithABruteForceScan) {
  const WristModel m = WristModel::Build(WristParams{});
  int boundaries = 0, second_root = 0;
  for (int leg = 0; leg < 3; ++leg) {
    for (const double held_offset : {-1.2, 0.0, 0.5, 2.0}) {
      for (const double roll_deg : {0.0, 6.0}) {
        const double held = m.theta_home()[leg] + held_offset, roll = DegToRad(roll_deg);
        const HeldReachableSet r = ComputeHeldReachableSet(m, leg, held, roll, m.tilt_reach_max());
        ASSERT_EQ(r.leg, leg);
        // The tilt limit the guidance may ask for lies inside the set in every direction.
        EXPECT_GT(r.tilt_min_over_azimuths, m.tilt_limit());
        EXPECT_LE(r.tilt_max_over_azimuths, m.tilt_reach_max());
        for (int j = 0; j < HeldReachableSet::kAzimuths; j += 3) {
          const double a = 2.0 * kPi * j / HeldReachableSet::kAzimuths;
          const double b = r.tilt_max[static_cast<std::size_t>(j)];
          EXPECT_TRUE(BruteForceReachable(m, ToDeflection({b - 1e-2, a}), roll, leg, held)) << leg << " " << j;
          if (b < r.tilt_search - 1e-6) {
            // Just outside, the solver finds no usable duct angle. The brute-force scan can find
            // a second root with the IK not scaled back there (math.md §3.4.1: the set is what the
            // degraded mode's solver can use, a conservative one); count those cases.
            EXPECT_FALSE(SolveDuctForHeldJoint(m, ToDeflection({b + 1e-3, a}), roll, leg, held,
                                               held - m.theta_home()[leg] + roll)
                             .ok);
            if (BruteForceReachable(m, ToDeflection({b + 1e-2, a}), roll, leg, held)) ++second_root;
            ++boundaries;
          }
        }
      }
    }
  }
  // The search reaches beyond the usable tilt: some azimuths must end inside it.
  EXPECT_GT(boundaries, 0);
  // Most boundaries are real ones (no usable pose just outside, by brute force).
  EXPECT_LE(second_root * 10, boundaries) << second_root << " of " << boundaries;
  std::printf("reachable-set boundaries checked: %d, with a second usable root just outside: %d\n", boundaries,
              second_root);
}

}  // namespace
}  // namespace swan
