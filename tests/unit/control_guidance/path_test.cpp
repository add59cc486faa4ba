// 3-D paths: helix sampling, closest-point projection, speed set-points, planning checks.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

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

}  // namespace
}  // namespace swan
