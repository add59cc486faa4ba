// Docking planner: the tables of math.md §6.2/§6.3 and geometric invariants over random cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "swan/control/docking.hpp"

namespace swan {
namespace {

const Vec2 kA(0.0, 0.0);
const Vec2 kP0(50.0, 50.0);  // (ξ, ζ) of the paper's object O = (50, 20, −50)

TEST(BrokenLine, ReproducesTheTableOfMath62) {
  struct Row {
    double phi0_deg;
    double step_sign;
    int n;
    double length;
  };
  // step_sign = sign of the backward φ_Δ: −1 left turns, +1 right turns (math.md §6.2).
  const Row rows[] = {{90, -1, 3, 71.8}, {90, +1, 16, 115.5}, {-90, +1, 8, 86.0}, {-90, -1, 12, 106.8}};
  for (const Row& r : rows) {
    const BrokenLine b = BuildBrokenLine(kA, kP0, DegToRad(r.phi0_deg), 2.5, r.step_sign * DegToRad(20.0));
    ASSERT_EQ(b.status, PlanStatus::kOk);
    EXPECT_EQ(b.n, r.n) << r.phi0_deg << " " << r.step_sign;
    EXPECT_NEAR(b.length, r.length, 0.05) << r.phi0_deg << " " << r.step_sign;
  }
}

TEST(CircleApproach, ReproducesTheTableOfMath63) {
  struct Row {
    double phi0_deg;
    int turn;
    double length;
  };
  const Row rows[] = {{90, +1, 72.3}, {90, -1, 116.3}, {-90, +1, 109.9}, {-90, -1, 89.2}};
  for (const Row& r : rows) {
    const CircleApproach c = BuildCircleApproach(kA, kP0, DegToRad(r.phi0_deg), 3.0, 7.2, r.turn);
    ASSERT_EQ(c.status, PlanStatus::kOk);
    EXPECT_NEAR(c.length, r.length, 0.05) << r.phi0_deg << " " << r.turn;
  }
}

TEST(BrokenLine, ThePapersSplitTerminationTestFailsForSmallOppositeAngles) {
  // Paper: |φA − φn| ≤ |φΔ| if φA φn > 0, ||φA − φn| − 2π| ≤ |φΔ| if φA φn < 0.
  const double phi_a = 0.1, phi_n = -0.1, step = DegToRad(20.0);
  const bool paper =
      phi_a * phi_n > 0 ? std::abs(phi_a - phi_n) <= step : std::abs(std::abs(phi_a - phi_n) - kTwoPi) <= step;
  EXPECT_FALSE(paper);                                   // wrongly keeps going
  EXPECT_TRUE(std::abs(WrapPi(phi_a - phi_n)) <= step);  // the wrapped test terminates
}

TEST(BrokenLine, InvariantsHoldOverRandomStartsAndTargets) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> pos(-60.0, 60.0), ang(-kPi, kPi), step_deg(10.0, 40.0);
  int ok = 0, failed = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Vec2 a(pos(rng), pos(rng)), p0(pos(rng), pos(rng));
    const double phi0 = ang(rng), r_l = 1.0 + 0.001 * trial;
    const double step = DegToRad(step_deg(rng)) * (trial % 2 ? 1.0 : -1.0);
    const BrokenLine b = BuildBrokenLine(a, p0, phi0, r_l, step);
    if (b.status != PlanStatus::kOk) {
      ASSERT_EQ(b.status, PlanStatus::kNoTermination);
      // Non-termination only happens close to the target (inside ≈ 2 polygon radii).
      EXPECT_LT((a - p0).norm(), 2.0 * PolygonRadius(r_l, step) + r_l);
      ++failed;
      continue;
    }
    ++ok;
    ASSERT_EQ(static_cast<int>(b.vertices.size()), b.n + 1);
    const double r_poly = PolygonRadius(r_l, step);
    // The polygon's centre: equidistant from P0, P1, P2 (if n ≥ 2 use it to check concyclicity).
    double sum = 0.0;
    for (int i = 1; i <= b.n; ++i) {
      const Vec2 seg = b.vertices[i - 1] - b.vertices[i];
      EXPECT_NEAR(seg.norm(), r_l, 1e-9);
      EXPECT_NEAR(WrapPi(Bearing(seg) - b.headings[i]), 0.0, 1e-9);
      EXPECT_NEAR(WrapPi(b.headings[i] - (phi0 + (i - 1) * step)), 0.0, 1e-9);
      sum += seg.norm();
      // Termination happens at the first vertex that passes the wrapped test.
      const Vec2 d = b.vertices[i] - a;
      const bool passes = d.norm() < 1e-9 || std::abs(WrapPi(Bearing(d) - b.headings[i])) <= std::abs(step);
      EXPECT_EQ(passes, i == b.n);
    }
    if (b.n >= 3) {
      // Circumcentre of P0, P1, P2; every vertex lies on that circle of radius r_poly.
      const Vec2 m = b.vertices[0] - r_l * 0.5 * HeadingDir(phi0);
      const double sgn = step > 0 ? -1.0 : 1.0;  // right turns: centre on the right
      const Vec2 centre = m + sgn * std::sqrt(r_poly * r_poly - 0.25 * r_l * r_l) * LeftNormal(phi0);
      for (const Vec2& v : b.vertices) EXPECT_NEAR((v - centre).norm(), r_poly, 1e-8);
    }
    EXPECT_NEAR(b.length, sum + (b.vertices.back() - a).norm(), 1e-9);
    EXPECT_NEAR(WrapPi(b.entry_heading - Bearing(b.vertices.back() - a)), 0.0, 1e-9);
  }
  EXPECT_GT(ok, 2500);
  EXPECT_GT(failed, 0);  // the random set must contain close starts
}

TEST(CircleApproach, TangencyAndEndHeadingInvariantsHoldOverRandomCases) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> pos(-60.0, 60.0), ang(-kPi, kPi), rad(2.0, 15.0);
  int ok = 0, inside = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const Vec2 a(pos(rng), pos(rng)), p0(pos(rng), pos(rng));
    const double phi0 = ang(rng), r_c = rad(rng), r_b = 0.5 * rad(rng);
    const int turn = trial % 2 ? 1 : -1;
    const CircleApproach c = BuildCircleApproach(a, p0, phi0, r_b, r_c, turn);
    const Vec2 p1 = p0 - r_b * HeadingDir(phi0);
    const Vec2 centre = p1 + turn * r_c * LeftNormal(phi0);
    if (c.status != PlanStatus::kOk) {
      ASSERT_EQ(c.status, PlanStatus::kStartInsideTurningCircle);
      EXPECT_LE((a - centre).norm(), r_c);
      ++inside;
      continue;
    }
    ++ok;
    EXPECT_NEAR((c.p1 - p1).norm(), 0.0, 1e-12);
    EXPECT_NEAR((c.tangent - c.centre).norm(), r_c, 1e-9);
    EXPECT_NEAR((c.tangent - a).dot(c.tangent - c.centre), 0.0, 1e-7 * (1 + (c.tangent - a).norm()));
    // Arc heading at T equals the straight-leg course χ; at P1 it equals φ0.
    EXPECT_NEAR(WrapPi(Bearing(c.tangent - c.centre) + turn * kPi / 2 - c.course), 0.0, 1e-9);
    EXPECT_NEAR(WrapPi(Bearing(c.p1 - c.centre) + turn * kPi / 2 - phi0), 0.0, 1e-9);
    EXPECT_NEAR(WrapPi(Bearing(c.tangent - a) - c.course), 0.0, 1e-9);
    // Rotating T about C by the sweep in the turn direction lands on P1.
    const double a_end = Bearing(c.tangent - c.centre) + turn * c.sweep;
    EXPECT_NEAR((c.centre + r_c * HeadingDir(a_end) - c.p1).norm(), 0.0, 1e-8);
    EXPECT_NEAR(c.length, (c.tangent - a).norm() + r_c * c.sweep + r_b, 1e-9);
  }
  EXPECT_GT(ok, 3500);
  EXPECT_GT(inside, 0);
}

// Legs must chain from A to P0, lengths must add up, and the last leg must be the braking leg
// along φ0.
void ExpectConsistent(const DockingPlan& plan, const DockParams& p, const Vec3& start) {
  ASSERT_EQ(plan.status, PlanStatus::kOk);
  ASSERT_FALSE(plan.legs.empty());
  EXPECT_NEAR((plan.legs.front().from - ToPlane(start)).norm(), 0.0, 1e-9);
  const Leg& last = plan.legs.back();
  EXPECT_EQ(last.kind, LegKind::kBraking);
  EXPECT_NEAR((last.to - ToPlane(p.target)).norm(), 0.0, 1e-9);
  if (p.constrained) {
    EXPECT_NEAR(WrapPi(Bearing(last.to - last.from) - p.final_heading), 0.0, 1e-9);
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < plan.legs.size(); ++i) {
    const Leg& l = plan.legs[i];
    sum += l.length;
    if (l.kind == LegKind::kArc) {
      EXPECT_NEAR(l.length, l.radius * l.sweep, 1e-9);
      const Vec2 end = l.centre + l.radius * HeadingDir(Bearing(l.from - l.centre) + l.turn * l.sweep);
      EXPECT_NEAR((end - l.to).norm(), 0.0, 1e-8);
    } else {
      EXPECT_NEAR(l.length, (l.to - l.from).norm(), 1e-9);
      EXPECT_GT(l.length, 1e-9);
    }
    if (i + 1 < plan.legs.size()) {
      EXPECT_NEAR((plan.legs[i + 1].from - l.to).norm(), 0.0, 1e-8) << i;
    }
  }
  EXPECT_NEAR(plan.length, sum, 1e-9);
}

TEST(PlanDocking, PaperExampleGivesTheShorterDirectionForBothMethods) {
  DockParams p;
  p.approach_length = 0.0;  // the paper's geometry, without the final approach (docs/guidance.md §11)
  const Vec3 start = Vec3::Zero();
  p.final_heading = DegToRad(90.0);
  DockingPlan bl = PlanDocking(p, start);
  ExpectConsistent(bl, p, start);
  EXPECT_EQ(bl.turn, +1);
  EXPECT_NEAR(bl.length, 71.8, 0.05);
  p.final_heading = DegToRad(-90.0);
  bl = PlanDocking(p, start);
  ExpectConsistent(bl, p, start);
  EXPECT_EQ(bl.turn, -1);
  EXPECT_NEAR(bl.length, 86.0, 0.05);
  p.method = DockMethod::kCircle;
  p.braking_length = 3.0;
  DockingPlan c = PlanDocking(p, start);
  ExpectConsistent(c, p, start);
  EXPECT_EQ(c.turn, -1);
  EXPECT_NEAR(c.length, 89.2, 0.05);
  p.turn = TurnRequest::kLeft;  // a requested direction is honoured even if longer
  c = PlanDocking(p, start);
  ExpectConsistent(c, p, start);
  EXPECT_EQ(c.turn, +1);
  EXPECT_NEAR(c.length, 109.9, 0.05);
}

TEST(PlanDocking, RandomStartsIncludingCloseAndBehindGiveConsistentPlans) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(-40.0, 40.0), ang(-kPi, kPi), unit(0.0, 1.0);
  int staged = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    DockParams p;
    p.target = Vec3(pos(rng), pos(rng), pos(rng));
    p.final_heading = ang(rng);
    p.method = trial % 2 ? DockMethod::kCircle : DockMethod::kBrokenLine;
    p.turn = static_cast<TurnRequest>(trial % 3);
    // A third of the starts are within 10 m of the target, many behind it.
    const Vec3 start = trial % 3 == 0 ? p.target + Vec3(10 * unit(rng) - 5, 3, 10 * unit(rng) - 5)
                                      : Vec3(pos(rng), pos(rng), pos(rng));
    const DockingPlan plan = PlanDocking(p, start);
    ExpectConsistent(plan, p, start);
    staged += plan.staged;
  }
  EXPECT_GT(staged, 10);
}

TEST(PlanDocking, CloseStartsFailWithAStatusWhenStagingIsNotAllowed) {
  DockParams p;
  p.approach_length = 0.0;  // the paper's geometry, without the final approach (docs/guidance.md §11)
  p.target = Vec3(0, 0, 0);
  p.final_heading = 0.0;
  p.allow_staging = false;
  const Vec3 close(-1.0, 0.0, -3.0);  // 1 m behind, 3 m left of the target
  p.method = DockMethod::kCircle;
  p.turn = TurnRequest::kLeft;
  EXPECT_EQ(PlanDocking(p, close).status, PlanStatus::kStartInsideTurningCircle);
  p.method = DockMethod::kBrokenLine;
  p.turn = TurnRequest::kAuto;
  // Scan starts within one polygon radius of the target: some must defeat both turn directions.
  int failures = 0;
  for (double dx = -7.0; dx <= 7.0; dx += 0.5) {
    for (double dz = -7.0; dz <= 7.0; dz += 0.5) {
      const Vec3 close_start(dx, 2.0, dz);
      p.allow_staging = false;
      const DockingPlan b = PlanDocking(p, close_start);
      if (b.status == PlanStatus::kOk) continue;
      EXPECT_EQ(b.status, PlanStatus::kNoTermination);
      ++failures;
      p.allow_staging = true;
      const DockingPlan s = PlanDocking(p, close_start);
      ExpectConsistent(s, p, close_start);
      EXPECT_TRUE(s.staged);
      EXPECT_EQ(s.broken_line.n, 1);
    }
  }
  EXPECT_GT(failures, 0);
}

TEST(PlanDocking, UnconstrainedModeIsTheStraightLineWithBrakingAtTheEnd) {
  DockParams p;
  p.constrained = false;
  const Vec3 start(0, 0, 0);
  const DockingPlan plan = PlanDocking(p, start);
  ExpectConsistent(plan, p, start);
  EXPECT_NEAR(plan.length, std::hypot(50.0, 50.0), 1e-9);
  EXPECT_NEAR(plan.legs.back().length, p.braking_length, 1e-12);
  EXPECT_NEAR(plan.final_heading, kPi / 4, 1e-12);
  EXPECT_EQ(PlanDocking(p, p.target + Vec3(0, 5, 0)).status, PlanStatus::kStartAtTarget);
}

// The final approach (docs/guidance.md §11) is the paper's plan to P0' = P0 − L_a·h(φ0) with its
// last leg stretched along the docking axis to P0: same legs up to there, L_a longer, and the
// last two legs (approach, braking) on the axis with the braking leg of length R_b.
TEST(PlanDocking, FinalApproachIsThePapersPlanToAShiftedTargetStretchedAlongTheAxis) {
  for (const DockMethod method : {DockMethod::kBrokenLine, DockMethod::kCircle}) {
    for (const double phi0_deg : {90.0, -90.0, 0.0, 180.0}) {
      DockParams p;
      p.method = method;
      p.final_heading = DegToRad(phi0_deg);
      p.approach_length = 12.0;
      const Vec3 start = Vec3::Zero();
      const DockingPlan with = PlanDocking(p, start);
      DockParams shifted = p;
      shifted.approach_length = 0.0;
      const Vec2 h = HeadingDir(p.final_heading);
      shifted.target = FromPlane(ToPlane(p.target) - p.approach_length * h, p.target.y());
      const DockingPlan paper = PlanDocking(shifted, start);
      ASSERT_EQ(with.status, PlanStatus::kOk);
      ASSERT_EQ(paper.status, PlanStatus::kOk);
      EXPECT_NEAR(with.length, paper.length + p.approach_length, 1e-9) << phi0_deg;
      ASSERT_EQ(with.legs.size(), paper.legs.size() + 1);
      for (std::size_t i = 0; i + 1 < paper.legs.size(); ++i) {
        EXPECT_NEAR((with.legs[i].to - paper.legs[i].to).norm(), 0.0, 1e-9) << i;
      }
      const Leg& approach = with.legs[with.legs.size() - 2];
      const Leg& braking = with.legs.back();
      EXPECT_TRUE(approach.approach);
      EXPECT_EQ(braking.kind, LegKind::kBraking);
      EXPECT_NEAR(braking.length, p.braking_length, 1e-9);
      EXPECT_NEAR((braking.to - ToPlane(p.target)).norm(), 0.0, 1e-9);
      const Vec2 d = approach.to - approach.from;
      EXPECT_NEAR(d.x() * h.y() - d.y() * h.x(), 0.0, 1e-9);  // on the axis
      EXPECT_GT(d.dot(h), 0.0);
      ExpectConsistent(with, p, start);
    }
  }
}

// The height-change spiral (docs/guidance.md §5.1): steep targets get a spiral through the start
// whose exit tangent points at the first way point of the plan made from the exit, at the target's
// height; that rest of the plan is PlanDocking's own from there. Checked over targets above and
// below, both methods, preset and free headings, and start headings all round.
TEST(PlanMissionDocking, ASteepTargetSpiralsFirstAndLeavesTangentTowardsThePlanFromTheExit) {
  std::mt19937 rng(1501);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  int spirals = 0;
  double worst_turn = 0.0;
  int tangent_exits = 0;
  for (int k = 0; k < 60; ++k) {
    DockParams p;
    const double bearing = angle(rng);
    const double horizontal = 10.0 + 30.0 * std::abs(std::sin(angle(rng)));
    const double height = (k % 2 == 0 ? 1.0 : -1.0) * (25.0 + 30.0 * std::abs(std::cos(angle(rng))));
    p.target = Vec3(horizontal * std::cos(bearing), height, -horizontal * std::sin(bearing));
    p.final_heading = angle(rng);
    p.constrained = k % 3 != 0;
    p.method = k % 4 == 1 ? DockMethod::kCircle : DockMethod::kBrokenLine;
    const double heading0 = angle(rng);
    const Vec3 start = Vec3::Zero();
    const DockingPlan direct = PlanDocking(p, start);
    ASSERT_EQ(direct.status, PlanStatus::kOk);
    const bool steep = FirstLegClimb(direct, 0.0, 10.0) > p.spiral_climb;
    const DockingPlan plan = PlanMissionDocking(p, start, heading0, 10.0);
    ASSERT_EQ(plan.status, PlanStatus::kOk);
    ASSERT_EQ(plan.spiral, steep) << k;
    if (!steep) {
      EXPECT_EQ(plan.legs.size(), direct.legs.size());
      continue;
    }
    ++spirals;
    const Leg& sp = plan.legs.front();
    ASSERT_EQ(sp.kind, LegKind::kSpiral);
    // Through the start, tangent to the start heading, on the side of the target.
    const Vec2 a = ToPlane(start);
    EXPECT_NEAR((a - sp.centre).norm(), p.spiral_radius, 1e-9);
    EXPECT_NEAR((sp.centre - a).dot(HeadingDir(heading0)), 0.0, 1e-9);
    const Vec2 to_target = ToPlane(p.target) - a;
    const Vec2 h0 = HeadingDir(heading0);
    EXPECT_GE(sp.turn * (h0.x() * to_target.y() - h0.y() * to_target.x()), 0.0);
    // The exit: on the circle, the plan from it at the target's height, leaving along the tangent.
    EXPECT_NEAR((sp.to - sp.centre).norm(), p.spiral_radius, 1e-9);
    const DockingPlan rest = PlanDocking(p, FromPlane(sp.to, p.target.y()));
    ASSERT_EQ(rest.legs.size() + 1, plan.legs.size());
    for (std::size_t i = 0; i < rest.legs.size(); ++i) {
      EXPECT_NEAR((plan.legs[i + 1].to - rest.legs[i].to).norm(), 0.0, 1e-9) << k << " leg " << i;
    }
    // The exit makes the turn onto the next leg as small as any point of the circle does
    // (brute force every degree; the planner scans every 5° and refines): the turn at the exit
    // is the angle between the circle's tangent and the way to the plan's first way point.
    const auto turn_at = [&](const Vec2& e, const Vec2& q) {
      const Vec2 radial = (e - sp.centre) / p.spiral_radius;
      const Vec2 tangent = sp.turn * Vec2(-radial.y(), radial.x());
      return std::acos(std::clamp(tangent.dot((q - e).normalized()), -1.0, 1.0));
    };
    const double chosen = turn_at(sp.to, plan.legs[1].to);
    double best = kPi;
    for (int i = 0; i < 360; ++i) {
      const Vec2 e = sp.centre + p.spiral_radius * HeadingDir(DegToRad(i));
      const DockingPlan from_e = PlanDocking(p, FromPlane(e, p.target.y()));
      if (from_e.status == PlanStatus::kOk) best = std::min(best, turn_at(e, from_e.legs.front().to));
    }
    EXPECT_LE(chosen, best + DegToRad(5.0)) << k;
    worst_turn = std::max(worst_turn, chosen);
    if (chosen < DegToRad(2.0)) ++tangent_exits;
    // The sweep holds the height change at the spiral's slope.
    EXPECT_GE(sp.sweep * p.spiral_radius * std::tan(p.spiral_climb), std::abs(height) - 1e-9) << k;
    EXPECT_LT(sp.sweep, kTwoPi + std::abs(height) / std::tan(p.spiral_climb) / p.spiral_radius) << k;
  }
  EXPECT_GT(spirals, 20);
  // Most exits are tangent; where the broken line's vertex count changes with the start, or the
  // first way point lies inside the circle, no point is, and the vehicle turns onto the first leg
  // by less than a right angle.
  EXPECT_GE(tangent_exits, 3 * spirals / 4) << tangent_exits << " of " << spirals;
  EXPECT_LT(worst_turn, kPi / 2);
}

// The paper's example mission climbs 20 m over its first leg at 14-31 deg: no spiral, the plan is
// PlanDocking's.
TEST(PlanMissionDocking, ThePapersExampleIsFlownWithoutASpiral) {
  for (const double phi0 : {kPi / 2, -kPi / 2}) {
    DockParams p;
    p.final_heading = phi0;
    const DockingPlan plan = PlanMissionDocking(p, Vec3::Zero(), 0.0, 10.0);
    const DockingPlan direct = PlanDocking(p, Vec3::Zero());
    EXPECT_FALSE(plan.spiral);
    EXPECT_NEAR(plan.length, direct.length, 1e-12);
  }
}

}  // namespace
}  // namespace swan
