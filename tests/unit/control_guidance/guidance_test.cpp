// LOS set-points, segment/arc tracking, turn hysteresis and the min-speed bound.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "swan/control/guidance.hpp"
#include "swan/control/min_speed.hpp"

namespace swan {
namespace {

// The paper's heading formula with its quadrant fix-up (paper §6.1): −atan(Δz/Δx), ±π when the
// goal lies behind (Δx < 0).
double PaperHeading(double dx, double dz) {
  const double base = -std::atan(dz / dx);
  if (dx > 0) return base;
  return dz < 0 ? base + kPi : base - kPi;
}

TEST(Los, HeadingAgreesWithThePaperFormulaInAllFourQuadrants) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> c(-100.0, 100.0);
  int quadrant_count[4] = {0, 0, 0, 0};
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(c(rng), c(rng), c(rng)), t(c(rng), c(rng), c(rng));
    const double dx = t.x() - p.x(), dz = t.z() - p.z();
    if (std::abs(dx) < 1e-3) continue;
    ++quadrant_count[(dx > 0 ? 0 : 1) + (dz > 0 ? 0 : 2)];
    EXPECT_NEAR(WrapPi(LosToPoint(p, t).heading - PaperHeading(dx, dz)), 0.0, 1e-12);
  }
  for (int q : quadrant_count) EXPECT_GT(q, 100);
}

TEST(Los, PitchUsesHorizontalRangeAndEqualsThePaperFormulaWhenTheGoalIsAlongX0) {
  const Vec3 p(1, 2, 3);
  EXPECT_NEAR(LosToPoint(p, p + Vec3(30, 10, 0)).pitch, std::atan(10.0 / 30.0), 1e-15);
  // Off the X0 axis the paper's atan(Δy/Δx) is wrong; the range is hypot(Δx, Δz).
  EXPECT_NEAR(LosToPoint(p, p + Vec3(30, 10, -40)).pitch, std::atan(10.0 / 50.0), 1e-15);
  EXPECT_NEAR(LosToPoint(p, p + Vec3(-30, -10, 40)).pitch, -std::atan(10.0 / 50.0), 1e-15);
}

TEST(Los, HeadingTowardsMinusZ0IsALeftTurnOfPlusNinetyDegrees) {
  // math.md §1.1/§1.3: φ > 0 turns the nose from X0 towards −Z0.
  EXPECT_NEAR(LosToPoint(Vec3::Zero(), Vec3(0, 0, -5)).heading, kPi / 2, 1e-15);
  EXPECT_NEAR(LosToPoint(Vec3::Zero(), Vec3(0, 0, 5)).heading, -kPi / 2, 1e-15);
}

TEST(SegmentTrack, CrossTrackIsPositiveLeftAndTheLookaheadLawSteersBack) {
  const Vec2 a(0, 0), b(10, 10);
  const double alpha = kPi / 4;
  const Vec2 left = a + 3.0 * HeadingDir(alpha) + 2.0 * LeftNormal(alpha);
  const SegmentTrack t = TrackSegment(left, a, b, 5.0);
  EXPECT_NEAR(t.along, 3.0, 1e-12);
  EXPECT_NEAR(t.cross_track, 2.0, 1e-12);
  EXPECT_NEAR(t.heading_ref, alpha - std::atan(2.0 / 5.0), 1e-12);
  EXPECT_NEAR(t.length, std::sqrt(200.0), 1e-12);
}

TEST(ArcTrack, OnTheCircleTheReferenceIsTheTangentInTheDirectionOfTravel) {
  const Vec2 c(3, -2);
  for (int turn : {+1, -1}) {
    for (double ang = -3.0; ang < 3.0; ang += 0.37) {
      const Vec2 p = c + 7.2 * HeadingDir(ang);
      const ArcTrack t = TrackArc(p, c, 7.2, turn, 5.0);
      EXPECT_NEAR(t.cross_track, 0.0, 1e-12);
      // Moving along heading_ref increases the polar angle in the turn direction.
      const Vec2 step = p + 1e-4 * HeadingDir(t.heading_ref);
      EXPECT_GT(turn * WrapPi(Bearing(step - c) - ang), 0.0);
      EXPECT_NEAR(HeadingDir(t.heading_ref).dot(p - c), 0.0, 1e-9);
    }
    // Inside the circle a CCW arc has the path on the right → e > 0 (left of path) for turn = +1.
    EXPECT_GT(TrackArc(c + Vec2(1, 0), c, 7.2, +1, 5.0).cross_track, 0.0);
    EXPECT_LT(TrackArc(c + Vec2(1, 0), c, 7.2, -1, 5.0).cross_track, 0.0);
  }
}

TEST(TurnHysteresis, KeepsTheTurnDirectionNearPlusMinusPiAndReleasesOutsideTheBand) {
  TurnHysteresis h(DegToRad(10.0));
  EXPECT_GT(h.Apply(DegToRad(175.0)), 0.0);
  // The error jumps across ±π: keep turning left (positive error, magnitude ≈ 185°).
  EXPECT_NEAR(h.Apply(DegToRad(-176.0)), DegToRad(184.0), 1e-12);
  EXPECT_NEAR(h.Apply(DegToRad(-178.0)), DegToRad(182.0), 1e-12);
  // Outside the band the plain wrapped error is used again.
  EXPECT_NEAR(h.Apply(DegToRad(-160.0)), DegToRad(-160.0), 1e-12);
  EXPECT_LT(h.Apply(DegToRad(-176.0)), 0.0);  // −176° keeps the new sign
  TurnHysteresis plain(0.0);
  EXPECT_GT(plain.Apply(DegToRad(179.0)), 0.0);
  EXPECT_LT(plain.Apply(DegToRad(-179.0)), 0.0);  // no band: it flips
}

TEST(MinSpeed, ReproducesTheTableOfMath7) {
  const VehicleModelParams m;
  const double table[][2] = {{5, 0.44}, {10, 0.62}, {20, 0.88}, {30, 1.06}, {45, 1.26}, {90, 1.50}};
  for (const auto& row : table) {
    EXPECT_NEAR(MinForwardSpeed(m, DegToRad(row[0]), m.delta_d_max), row[1], 0.005) << row[0];
  }
  EXPECT_NEAR(RadToDeg(MaxPitchAtSpeed(m, 1.0, m.delta_d_max)), 26.5, 0.05);
  EXPECT_NEAR(MaxSpeedAtThrust(m, 100.0, DegToRad(25.0)), 1.90, 0.005);
}

TEST(MinSpeed, MaxPitchIsTheInverseOfMinSpeed) {
  const VehicleModelParams m;
  for (double psi = 0.05; psi < 1.5; psi += 0.1) {
    const double v = MinForwardSpeed(m, psi, 0.7 * m.delta_d_max);
    EXPECT_NEAR(MaxPitchAtSpeed(m, v, 0.7 * m.delta_d_max), psi, 1e-12);
  }
  EXPECT_NEAR(MaxPitchAtSpeed(m, 10.0, m.delta_d_max), kPi / 2, 1e-15);
}

}  // namespace
}  // namespace swan
