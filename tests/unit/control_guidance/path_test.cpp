// 3-D paths: helix sampling, closest-point projection, speed set-points, planning checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "swan/control/autopilot.hpp"
#include "swan/control/path.hpp"

namespace swan {
namespace {

PathParams Helix(HelixAxis axis, double radius, double climb, double turns) {
  PathParams p;
  p.kind = PathKind::kHelix;
  p.helix.axis = axis;
  p.helix.centre = Vec3(5, -3, 2);
  p.helix.radius = radius;
  p.helix.climb_per_turn = climb;
  p.helix.turns = turns;
  return p;
}

TEST(Path3, HelixSamplesLieOnTheCylinderAndTheLengthIsThatOfTheChordPolygon) {
  for (HelixAxis axis : {HelixAxis::kVertical, HelixAxis::kX0}) {
    const PathParams p = Helix(axis, 8.0, 6.0, 1.5);
    Path3 path;
    ASSERT_EQ(Path3::Build(p, path), PlanStatus::kOk);
    const Vec3 a = axis == HelixAxis::kVertical ? Vec3::UnitY() : Vec3::UnitX();
    for (const Vec3& q : path.points()) {
      const Vec3 r = q - p.helix.centre;
      EXPECT_NEAR((r - r.dot(a) * a).norm(), 8.0, 1e-9);
    }
    const int pieces = path.segment_count();
    const double dth = kTwoPi * 1.5 / pieces;
    const double chord = std::hypot(2 * 8.0 * std::sin(dth / 2), 6.0 * dth / kTwoPi);
    EXPECT_NEAR(path.length(), pieces * chord, 1e-9);
    // The smooth helix is longer by at most the chord error R dθ²/24 per radian of arc.
    EXPECT_NEAR(path.length(), 1.5 * std::hypot(kTwoPi * 8.0, 6.0), 1.5 * kTwoPi * 8.0 * dth * dth / 24 * 1.01);
    // Advance along the axis: 1.5 turns × 6 m.
    EXPECT_NEAR((path.points().back() - path.points().front()).dot(a), 9.0, 1e-9);
  }
}

TEST(Path3, ProjectionMatchesABruteForceSearchOverRandomPoints) {
  const PathParams p = Helix(HelixAxis::kVertical, 6.0, 4.0, 2.0);
  Path3 path;
  ASSERT_EQ(Path3::Build(p, path), PlanStatus::kOk);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> c(-15.0, 15.0);
  for (int i = 0; i < 100; ++i) {
    const Vec3 q = p.helix.centre + Vec3(c(rng), c(rng) * 0.5, c(rng));
    const PathProjection proj = path.Project(q);
    double best = std::numeric_limits<double>::infinity();
    for (double s = 0.0; s <= path.length(); s += 1e-3) best = std::min(best, (path.PointAt(s) - q).norm());
    EXPECT_NEAR(proj.distance, best, 1e-5);
    EXPECT_NEAR((path.PointAt(proj.along) - proj.closest).norm(), 0.0, 1e-9);
  }
}

TEST(Path3, CrossTrackOnAStraightPolylineIsThePerpendicularDistance) {
  PathParams p;
  p.points = {Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(10, 10, 0)};
  Path3 path;
  ASSERT_EQ(Path3::Build(p, path), PlanStatus::kOk);
  const PathProjection a = path.Project(Vec3(4, 3, -4));
  EXPECT_NEAR(a.distance, 5.0, 1e-12);
  EXPECT_NEAR(a.along, 4.0, 1e-12);
  EXPECT_EQ(path.SourceIndex(a.segment), 0);
  const PathProjection b = path.ProjectNear(Vec3(11, 6, 0), 15.0, 8.0);
  EXPECT_NEAR(b.distance, 1.0, 1e-12);
  EXPECT_NEAR(b.along, 16.0, 1e-12);
  EXPECT_EQ(path.SourceIndex(b.segment), 1);
  EXPECT_NEAR(path.length(), 20.0, 1e-12);
  // Beyond the end the path is extended along its last tangent.
  EXPECT_NEAR((path.PointAt(23.0) - Vec3(10, 13, 0)).norm(), 0.0, 1e-12);
}

TEST(PathSpeed, X0ModeDividesByTheDirectionCosineAndCapsAtSpeedMax) {
  PathParams p;
  p.speed = 1.0;
  p.speed_max = 1.5;
  const double c30 = std::cos(DegToRad(30.0));
  EXPECT_NEAR(PathSpeedRef(p, Vec3(c30, 0.5, 0)), 1.0 / c30, 1e-15);
  EXPECT_DOUBLE_EQ(PathSpeedRef(p, Vec3(0.1, 0, 0.99)), 1.5);
  p.speed_mode = PathSpeedMode::kAlongPath;
  EXPECT_DOUBLE_EQ(PathSpeedRef(p, Vec3(0.1, 0, 0.99)), 1.0);
}

PlanReport CheckPath(const PathParams& pp) {
  MissionParams m;
  m.type = MissionType::kPath;
  m.path = pp;
  return CheckMission(AttitudeParams{}, SpeedParams{}, GuidanceParams{}, m, VehicleModelParams{}, Vec3::Zero());
}

TEST(PathPlanning, ASteepClimbIsRejectedWithTheNeededSpeedInTheMessage) {
  PathParams steep = Helix(HelixAxis::kVertical, 5.0, 15.0, 1.0);  // atan(15/31.4) = 25.5° climb
  steep.speed_mode = PathSpeedMode::kAlongPath;
  const PlanReport r = CheckPath(steep);
  EXPECT_EQ(r.status, PlanStatus::kPitchBeyondLimit);
  // A steady climb at γ = 25.5° with |δd| ≤ 0.7·25° = 17.5° flies at the angle of attack
  // α = atan(sqrt(tan 17.5° · d2x/d2y)) (thrust balances drag), so it needs the pitch γ + α and
  // the paper's bound for that pitch: sqrt(15.70 sin(γ + α)/(0.6·25·tan 17.5°)).
  const double alpha = std::atan(std::sqrt(std::tan(DegToRad(17.5)) * 25.0 / 125.0));
  const double needed = std::sqrt(80 * 9.81 * 0.02 * std::sin(std::atan(15.0 / (kTwoPi * 5.0)) + alpha) /
                                  (0.6 * 25 * std::tan(DegToRad(17.5))));
  char want[32];
  std::snprintf(want, sizeof want, "%.2f m/s", needed);
  EXPECT_NE(r.message.find(want), std::string::npos) << r.message;
  steep.speed = needed + 0.01;
  steep.speed_max = 2.0;
  EXPECT_EQ(CheckPath(steep).status, PlanStatus::kOk);
}

TEST(PathPlanning, X0SpeedModeOnAVerticalHelixIsRejected) {
  EXPECT_EQ(CheckPath(Helix(HelixAxis::kVertical, 10.0, 5.0, 1.0)).status, PlanStatus::kSpeedBeyondLimit);
  // A corkscrew climbing at 3.1° is flyable at 1 m/s along X0; one at 17.4° is not (needs 1.33 m/s).
  EXPECT_EQ(CheckPath(Helix(HelixAxis::kX0, 0.7, 80.0, 2.0)).status, PlanStatus::kOk);
  EXPECT_EQ(CheckPath(Helix(HelixAxis::kX0, 2.0, 40.0, 2.0)).status, PlanStatus::kPitchBeyondLimit);
  PathParams empty;
  EXPECT_EQ(CheckPath(empty).status, PlanStatus::kEmptyPath);
}

// ---- corners (docs/guidance.md §8.1, math.md §6.5) -----------------------------------------

/// A polyline 30 m along X0, then 30 m after turning left by `turn_deg`.
std::vector<Vec3> OneCorner(double turn_deg) {
  const double a = DegToRad(turn_deg);
  return {Vec3(0, 0, 0), Vec3(30, 0, 0), Vec3(30 + 30 * std::cos(a), 0, -30 * std::sin(a))};
}

/// Distance from q to the segment a-b.
double SegmentDistance(const Vec3& q, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double t = std::clamp((q - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + t * d - q).norm();
}

TEST(PathCorners, TheArcIsTangentToBothSegmentsAndStaysWithinTheDeviation) {
  for (double turn : {30.0, 60.0, 90.0, 120.0}) {
    const std::vector<Vec3> pts = OneCorner(turn);
    const std::vector<PathCorner> corners = FindCorners(pts, DegToRad(20.0), 0.5);
    ASSERT_EQ(corners.size(), 1u);
    EXPECT_NEAR(RadToDeg(corners[0].turn), turn, 1e-9);
    const std::vector<Vec3> f = FilletCorners(pts, corners, 0.001);
    // Every arc point keeps the same distance R from one centre (a circle), the largest distance
    // from the polyline is the requested deviation (or less, when the segments limit R), and the
    // arc leaves the first segment and joins the second one on them (tangent points).
    double worst = 0.0;
    for (const Vec3& q : f)
      worst = std::max(worst, std::min(SegmentDistance(q, pts[0], pts[1]), SegmentDistance(q, pts[1], pts[2])));
    EXPECT_NEAR(worst, 0.5, 2e-3) << turn;  // 30 m segments never limit these
    for (std::size_t i = 2; i + 1 < f.size(); ++i) EXPECT_LE((f[i] - f[i - 1]).norm(), 0.001 + 1e-12);
    const Vec3 start = f[1];
    const Vec3 end = f[f.size() - 2];
    EXPECT_NEAR(SegmentDistance(start, pts[0], pts[1]), 0.0, 1e-9);
    EXPECT_NEAR(SegmentDistance(end, pts[1], pts[2]), 0.0, 1e-9);
    EXPECT_NEAR((pts[1] - start).norm(), corners[0].radius * std::tan(DegToRad(turn) / 2), 1e-9);
  }
  // Short segments limit the radius: the arc then starts half-way along the shorter segment.
  const std::vector<Vec3> shortp = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 0, -30)};
  const std::vector<PathCorner> c = FindCorners(shortp, DegToRad(20.0), 0.5);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(c[0].radius, 1.0, 1e-9);  // half of 2 m over tan 45°
  // Gentle vertices are left alone.
  EXPECT_TRUE(FindCorners(OneCorner(15.0), DegToRad(20.0), 0.5).empty());
}

TEST(SteadyTurn, TheTurnSatisfiesTheSurgeSwayAndYawBalances) {
  const VehicleModelParams m;
  for (double deg : {5.0, 10.0, 17.5, 25.0}) {
    const double d = DegToRad(deg);
    const SteadyTurn t = SteadyTurnAt(m, d);
    const double T = t.thrust_per_speed2, r = t.rate_per_speed, w = t.drift;  // per unit u
    EXPECT_NEAR(T * std::cos(d), m.d2x + m.mass * w * r, 1e-6 * T) << deg;
    EXPECT_NEAR(m.d2y * w * w, m.mass * r + T * std::sin(d), 1e-6 * T) << deg;
    EXPECT_NEAR(m.thrust_arm * T * std::sin(d), m.yaw_damping * r * r, 1e-6 * T) << deg;
    EXPECT_NEAR(t.radius, std::hypot(1.0, w) / r, 1e-12);
  }
  // The radius is speed-independent at a deflection; at 1 m/s the thrust limit binds, so the
  // smallest radius there is that of the deflection whose thrust is thrust_max.
  const double d_plan = DegToRad(17.5);
  EXPECT_GT(SteadyTurnAt(m, d_plan).thrust_per_speed2, 100.0);
  EXPECT_NEAR(MinTurnRadius(m, d_plan, 0.2, 100.0), SteadyTurnAt(m, d_plan).radius, 1e-12);
  const double r1 = MinTurnRadius(m, d_plan, 1.0, 100.0);
  EXPECT_GT(r1, SteadyTurnAt(m, d_plan).radius);
  EXPECT_GT(MinTurnRadius(m, d_plan, 1.5, 100.0), r1);
}

TEST(LowBranch, TheAngleOfAttackSolvesTheSteadyBalanceAndVanishesOnALevelLine) {
  const VehicleModelParams m;
  EXPECT_EQ(LowBranchAngleOfAttack(m, 0.0, 1.0), 0.0);
  const double c = m.mass * 9.81 * m.metacentric_height;
  for (double v : {0.5, 1.0, 1.5}) {
    const double k = m.thrust_arm * m.d2y * v * v;
    EXPECT_NEAR(LowBranchMaxClimb(m, v), c / (4 * k), 1e-12);
    EXPECT_NEAR(HighBranchLevelAngleOfAttack(m, v), c / k, 1e-12);
    for (double f : {-0.9, -0.3, 0.2, 0.8}) {
      const double g = f * LowBranchMaxClimb(m, v);
      const double a = LowBranchAngleOfAttack(m, g, v);
      EXPECT_NEAR(k * a * std::abs(a), c * (g + a), 1e-9);
      EXPECT_LT(a * g, 0.0);                        // a climb flies with the velocity above the nose
      EXPECT_LT(std::abs(a), c / (2 * k) + 1e-12);  // below the fold's |α|
    }
  }
}

TEST(PathPlanning, ACornerSharperThanTheTurnRadiusAllowsIsRefusedNamingItAndTheRadius) {
  PathParams p;
  p.speed_mode = PathSpeedMode::kAlongPath;
  p.points = OneCorner(90.0);
  EXPECT_EQ(CheckPath(p).status, PlanStatus::kOk);
  p.points = OneCorner(120.0);
  const PlanReport r = CheckPath(p);
  ASSERT_EQ(r.status, PlanStatus::kCornerTooSharp);
  EXPECT_EQ(r.key, "mission.path.points[1]");
  EXPECT_NE(r.message.find("corner at point 1 (30.0, 0.0, 0.0) turns by 120.0 deg"), std::string::npos) << r.message;
  char want[64];
  std::snprintf(want, sizeof want, "at least %.2f m", MinTurnRadius(VehicleModelParams{}, DegToRad(17.5), 1.0, 100.0));
  EXPECT_NE(r.message.find(want), std::string::npos) << r.message;
  // The arc allowed within 0.5 m is 0.5/(1 − cos 60°) = 1.00 m; the message says what would do.
  EXPECT_NE(r.message.find("radius of 1.00 m only"), std::string::npos) << r.message;
  // Accepting a larger deviation makes the corner flyable.
  p.corner_deviation = 1.0;
  EXPECT_EQ(CheckPath(p).status, PlanStatus::kOk);
  // And the corner check can be switched off.
  p.corner_deviation = 0.5;
  p.corner_turn_min = kPi;
  EXPECT_EQ(CheckPath(p).status, PlanStatus::kOk);
}

}  // namespace
}  // namespace swan
