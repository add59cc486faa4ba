#include "swan/control/docking.hpp"

#include "swan/common/error.hpp"

#include <algorithm>
#include <cmath>

namespace swan {

const char* PlanStatusName(PlanStatus s) {
  switch (s) {
    case PlanStatus::kOk: return "ok";
    case PlanStatus::kStartInsideTurningCircle: return "start_inside_turning_circle";
    case PlanStatus::kNoTermination: return "no_termination";
    case PlanStatus::kStartAtTarget: return "start_at_target";
    case PlanStatus::kPitchBeyondLimit: return "pitch_beyond_limit";
    case PlanStatus::kCornerTooSharp: return "corner_too_sharp";
    case PlanStatus::kSpeedBeyondLimit: return "speed_beyond_limit";
    case PlanStatus::kEmptyPath: return "empty_path";
    case PlanStatus::kInvalidRequest: return "invalid_request";
    case PlanStatus::kNotPlanned: return "not_planned";
  }
  return "unknown";
}

double PolygonRadius(double segment_length, double turn_angle) {
  return segment_length / (2.0 * std::sin(std::abs(turn_angle) / 2.0));
}

// math.md §6.2, with the wrapped termination test.
BrokenLine BuildBrokenLine(const Vec2& a, const Vec2& p0, double phi0, double segment_length, double turn_step) {
  BrokenLine out;
  if (!(segment_length > 0.0) || !(std::abs(turn_step) > 1e-6)) {
    out.status = PlanStatus::kInvalidRequest;
    return out;
  }
  const int n_max = static_cast<int>(std::ceil(kTwoPi / std::abs(turn_step))) + 1;
  out.vertices.reserve(static_cast<std::size_t>(n_max) + 1);
  out.headings.reserve(static_cast<std::size_t>(n_max) + 1);
  out.vertices.push_back(p0);
  out.headings.push_back(WrapPi(phi0));
  double phi = phi0;
  for (int i = 1; i <= n_max; ++i) {
    const Vec2 p = out.vertices.back() - segment_length * HeadingDir(phi);
    out.vertices.push_back(p);
    out.headings.push_back(WrapPi(phi));
    const Vec2 d = p - a;
    const double dist = d.norm();
    const bool on_vertex = dist < 1e-9;
    const double phi_a = on_vertex ? phi : Bearing(d);
    if (on_vertex || std::abs(WrapPi(phi_a - phi)) <= std::abs(turn_step)) {
      out.status = PlanStatus::kOk;
      out.n = i;
      out.entry_heading = WrapPi(phi_a);
      out.length = i * segment_length + dist;
      return out;
    }
    phi += turn_step;
  }
  out.status = PlanStatus::kNoTermination;
  return out;
}

// math.md §6.3 (corrected: A offset and atan2).
CircleApproach BuildCircleApproach(const Vec2& a, const Vec2& p0, double phi0, double braking_length, double radius,
                                   int turn) {
  CircleApproach c;
  c.turn = turn >= 0 ? +1 : -1;
  c.radius = radius;
  c.p1 = p0 - braking_length * HeadingDir(phi0);
  c.centre = c.p1 + c.turn * radius * LeftNormal(phi0);
  const Vec2 ca = c.centre - a;
  const double d = ca.norm();
  if (!(d > radius)) {
    c.status = PlanStatus::kStartInsideTurningCircle;
    return c;
  }
  c.tangent_length = std::sqrt(d * d - radius * radius);
  const double gamma = std::asin(radius / d);
  c.course = WrapPi(Bearing(ca) - c.turn * gamma);
  c.tangent = a + c.tangent_length * HeadingDir(c.course);
  const double a_t = Bearing(c.tangent - c.centre);
  const double a_1 = Bearing(c.p1 - c.centre);
  c.sweep = WrapTwoPi(c.turn * (a_1 - a_t));
  if (c.sweep > kTwoPi - 1e-9) c.sweep = 0.0;  // start on the approach axis: T = P1
  c.length = c.tangent_length + radius * c.sweep + braking_length;
  c.status = PlanStatus::kOk;
  return c;
}

namespace {

Leg MakeLine(LegKind kind, const Vec2& from, const Vec2& to) {
  return {.kind = kind, .from = from, .to = to, .length = (to - from).norm()};
}

// Legs of a broken line entered from `entry` (the start or the staging point).
void AppendBrokenLineLegs(const BrokenLine& b, std::vector<Leg>& legs) {
  for (int i = b.n; i >= 2; --i) {
    legs.push_back(
        MakeLine(LegKind::kLine, b.vertices[static_cast<std::size_t>(i)], b.vertices[static_cast<std::size_t>(i - 1)]));
  }
  legs.push_back(MakeLine(LegKind::kBraking, b.vertices[1], b.vertices[0]));
}

BrokenLine BestBrokenLine(const Vec2& a, const DockParams& p) {
  const double step = std::abs(p.turn_angle);
  // Backward step +φ_Δ gives right turns in forward time (math.md §6.2).
  const BrokenLine left = BuildBrokenLine(a, ToPlane(p.target), p.final_heading, p.segment_length, -step);
  const BrokenLine right = BuildBrokenLine(a, ToPlane(p.target), p.final_heading, p.segment_length, +step);
  if (p.turn == TurnRequest::kLeft) return left;
  if (p.turn == TurnRequest::kRight) return right;
  if (left.status != PlanStatus::kOk) return right;
  if (right.status != PlanStatus::kOk) return left;
  return left.length <= right.length ? left : right;
}

CircleApproach BestCircle(const Vec2& a, const DockParams& p) {
  const Vec2 p0 = ToPlane(p.target);
  const CircleApproach left = BuildCircleApproach(a, p0, p.final_heading, p.braking_length, p.circle_radius, +1);
  const CircleApproach right = BuildCircleApproach(a, p0, p.final_heading, p.braking_length, p.circle_radius, -1);
  if (p.turn == TurnRequest::kLeft) return left;
  if (p.turn == TurnRequest::kRight) return right;
  if (left.status != PlanStatus::kOk) return right;
  if (right.status != PlanStatus::kOk) return left;
  return left.length <= right.length ? left : right;
}

void AppendCircleLegs(const CircleApproach& c, const Vec2& p0, std::vector<Leg>& legs) {
  if (c.sweep > 0.0) {
    legs.push_back({.kind = LegKind::kArc,
                    .from = c.tangent,
                    .to = c.p1,
                    .centre = c.centre,
                    .radius = c.radius,
                    .turn = c.turn,
                    .sweep = c.sweep,
                    .length = c.radius * c.sweep});
  }
  legs.push_back(MakeLine(LegKind::kBraking, c.p1, p0));
}

double TotalLength(const std::vector<Leg>& legs) {
  double length = 0.0;
  for (const Leg& l : legs) length += l.length;
  return length;
}

// Paper mode 1: straight LOS to P0, braking over the last R_b on the same line. False (and
// plan.status set) when there is nothing to plan.
bool PlanLineOfSight(const DockParams& p, const Vec2& a, const Vec2& p0, DockingPlan& plan) {
  const double range = (p0 - a).norm();
  if (range < 1e-6) {
    plan.status = PlanStatus::kStartAtTarget;
    return false;
  }
  plan.final_heading = Bearing(p0 - a);
  plan.turn = 0;
  const double braking = std::min(p.braking_length, range);
  const Vec2 p1 = p0 - braking * HeadingDir(plan.final_heading);
  if (range > braking) plan.legs.push_back(MakeLine(LegKind::kTransit, a, p1));
  plan.legs.push_back(MakeLine(LegKind::kBraking, p1, p0));
  return true;
}

// Constrained docking on the broken line (math.md §6.2), through a staging point when the start
// is too close and staging is allowed. False (and plan.status set) when it cannot be planned.
bool PlanBrokenLineApproach(const DockParams& p, const Vec2& a, const Vec2& p0, DockingPlan& plan) {
  BrokenLine b = BestBrokenLine(a, p);
  Vec2 entry = a;
  if (b.status != PlanStatus::kOk) {
    if (!p.allow_staging || b.status == PlanStatus::kInvalidRequest) {
      plan.status = b.status;
      plan.broken_line = b;
      return false;
    }
    // Staging point on the approach axis, well outside the polygon's circle (math.md §6.2).
    const double r_poly = PolygonRadius(p.segment_length, p.turn_angle);
    entry = p0 - (2.0 * r_poly + 2.0 * p.segment_length) * HeadingDir(plan.final_heading);
    plan.staged = true;
    plan.staging_point = entry;
    b = BestBrokenLine(entry, p);
    SWAN_DEMAND(b.status == PlanStatus::kOk);
  }
  // Forward-time turn at the vertices: heading[i] − heading[i+1] (n ≥ 2), else none.
  plan.turn = b.n >= 2 ? (WrapPi(b.headings[1] - b.headings[2]) > 0.0 ? +1 : -1) : 0;
  if (plan.staged) plan.legs.push_back(MakeLine(LegKind::kTransit, a, entry));
  plan.legs.push_back(
      MakeLine(plan.staged ? LegKind::kLine : LegKind::kTransit, entry, b.vertices[static_cast<std::size_t>(b.n)]));
  if (plan.legs.back().length < 1e-9) plan.legs.pop_back();
  AppendBrokenLineLegs(b, plan.legs);
  plan.broken_line = std::move(b);
  return true;
}

// Constrained docking on the circle (math.md §6.3), through a staging point as above.
bool PlanCircleApproach(const DockParams& p, const Vec2& a, const Vec2& p0, DockingPlan& plan) {
  CircleApproach c = BestCircle(a, p);
  Vec2 entry = a;
  if (c.status != PlanStatus::kOk) {
    if (!p.allow_staging) {
      plan.status = c.status;
      plan.circle = c;
      return false;
    }
    // Staging point on the approach axis: from there the line to P1 is itself tangent.
    const Vec2 p1 = p0 - p.braking_length * HeadingDir(plan.final_heading);
    entry = p1 - (2.0 * p.circle_radius + p.segment_length) * HeadingDir(plan.final_heading);
    plan.staged = true;
    plan.staging_point = entry;
    c = BestCircle(entry, p);
    SWAN_DEMAND(c.status == PlanStatus::kOk);
  }
  plan.turn = c.turn;
  if (plan.staged) plan.legs.push_back(MakeLine(LegKind::kTransit, a, entry));
  Leg first = MakeLine(plan.staged ? LegKind::kLine : LegKind::kTransit, entry, c.tangent);
  if (first.length > 1e-9) plan.legs.push_back(first);
  AppendCircleLegs(c, p0, plan.legs);
  plan.circle = c;
  return true;
}

DockingPlan PlanDockingCore(const DockParams& p, const Vec3& start) {
  DockingPlan plan;
  plan.method = p.method;
  plan.constrained = p.constrained;
  plan.start = start;
  plan.target = p.target;
  plan.final_heading = WrapPi(p.final_heading);
  const Vec2 a = ToPlane(start);
  const Vec2 p0 = ToPlane(p.target);
  plan.legs.reserve(static_cast<std::size_t>(std::ceil(kTwoPi / std::max(std::abs(p.turn_angle), 1e-3))) + 6);

  if (!(p.segment_length > 0.0) || !(p.braking_length > 0.0) || !(p.circle_radius > 0.0) ||
      !(std::abs(p.turn_angle) > 1e-6)) {
    plan.status = PlanStatus::kInvalidRequest;
    return plan;
  }
  const bool planned = !p.constrained                        ? PlanLineOfSight(p, a, p0, plan)
                       : p.method == DockMethod::kBrokenLine ? PlanBrokenLineApproach(p, a, p0, plan)
                                                             : PlanCircleApproach(p, a, p0, plan);
  if (!planned) return plan;
  plan.length = TotalLength(plan.legs);
  plan.status = PlanStatus::kOk;
  return plan;
}

}  // namespace

DockingPlan PlanDocking(const DockParams& p, const Vec3& start) {
  if (!(p.approach_length > 0.0)) return PlanDockingCore(p, start);
  const Vec2 a = ToPlane(start);
  const Vec2 p0 = ToPlane(p.target);
  Vec2 h = HeadingDir(p.final_heading);
  if (!p.constrained) {
    const double range = (p0 - a).norm();
    // Too close for a final approach on the line of sight: plan without it.
    if (range <= p.braking_length + p.approach_length) return PlanDockingCore(p, start);
    h = (p0 - a) / range;
  }
  // Plan to the virtual target P0' = P0 − L_a·h, then stretch its last (braking) leg, which ends
  // on the docking axis at P0', into the final approach to P1 and the braking leg P1 → P0.
  DockParams q = p;
  q.target = FromPlane(p0 - p.approach_length * h, p.target.y());
  DockingPlan plan = PlanDockingCore(q, start);
  plan.target = p.target;
  if (plan.status != PlanStatus::kOk) return plan;
  const Vec2 p1 = p0 - p.braking_length * h;
  Leg& last = plan.legs.back();
  if ((p1 - last.from).dot(h) > 1e-9) {
    last = MakeLine(LegKind::kLine, last.from, p1);
    last.approach = true;
    plan.legs.push_back(MakeLine(LegKind::kBraking, p1, p0));
  } else {
    last = MakeLine(LegKind::kBraking, last.from, p0);
  }
  plan.length = TotalLength(plan.legs);
  return plan;
}

double ClimbLength(double leg_length, double level_length) {
  return leg_length - std::min(level_length, 0.5 * leg_length);
}

double FirstLegClimb(const DockingPlan& plan, double start_y, double level_length) {
  if (plan.legs.empty()) return 0.0;
  const double climb_length = std::max(ClimbLength(plan.legs.front().length, level_length), 1e-9);
  return std::atan2(std::abs(plan.target.y() - start_y), climb_length);
}

namespace {

// The exit angle of a spiral (centre c, radius r, turn) whose tangent there points at q: the
// tangent from q touches the circle acos(r/d) before the bearing of q, d = |q − c| (a point
// inside, or on, the circle gets the angle whose tangent points straight at it).
double SpiralExitAngle(const Vec2& c, double r, int turn, const Vec2& q) {
  const double d = (q - c).norm();
  const double off = d > r ? std::acos(r / d) : kPi / 2;
  return Bearing(q - c) - turn * off;
}

}  // namespace

DockingPlan PlanMissionDocking(const DockParams& p, const Vec3& start, double start_heading, double level_length) {
  DockingPlan direct = PlanDocking(p, start);
  const double dy = p.target.y() - start.y();
  if (direct.status != PlanStatus::kOk || FirstLegClimb(direct, start.y(), level_length) <= p.spiral_climb) {
    return direct;
  }
  // The circle through A tangent to the start heading, turning towards the target.
  const Vec2 a = ToPlane(start);
  const Vec2 h = HeadingDir(start_heading);
  const Vec2 to_target = ToPlane(p.target) - a;
  const int turn = h.x() * to_target.y() - h.y() * to_target.x() >= 0.0 ? +1 : -1;
  const double r = p.spiral_radius;
  const Vec2 c = a + turn * r * Vec2(-h.y(), h.x());
  // The exit E and the plan from it depend on each other (the plan's first way point Q moves with
  // its start, in steps where the broken line's vertex count changes). E is the point of the
  // circle whose tangent points most nearly at the Q of its own plan: a scan every 5° of the
  // circle, then fixed-point steps E <- tangent point towards Q from the best one, keeping the best.
  const double y_d = p.target.y();
  auto misalignment = [&](double angle, DockingPlan& out) {
    const Vec2 e = c + r * HeadingDir(angle);
    out = PlanDocking(p, FromPlane(e, y_d));
    if (out.status != PlanStatus::kOk) return kPi;
    const Vec2 to_q = out.legs.front().to - e;
    if (to_q.norm() < 1e-9) return 0.0;
    return std::abs(WrapPi(Bearing(to_q) - (angle + turn * kPi / 2)));
  };
  DockingPlan plan, trial;  // plan: the best so far; trial: the last one tried
  double best_angle = 0.0;
  double best = 2.0 * kPi;
  const auto consider = [&](double angle) {
    if (const double m = misalignment(angle, trial); m < best) {
      best = m;
      best_angle = angle;
      plan = trial;
    }
  };
  for (int i = 0; i < 72; ++i) consider(i * kTwoPi / 72.0);
  trial = plan;
  for (int k = 0; k < 8 && best > 1e-9 && trial.status == PlanStatus::kOk; ++k) {
    consider(SpiralExitAngle(c, r, turn, trial.legs.front().to));
  }
  if (plan.status != PlanStatus::kOk) return plan;
  const Vec2 e = c + r * HeadingDir(best_angle);
  Leg spiral;
  spiral.kind = LegKind::kSpiral;
  spiral.from = a;
  spiral.to = e;
  spiral.centre = c;
  spiral.radius = r;
  spiral.turn = turn;
  spiral.climb = p.spiral_climb;
  // The arc from A to E, and as many whole turns before it as the height change needs.
  const double arc = std::fmod(turn * (Bearing(e - c) - Bearing(a - c)) + 2.0 * kTwoPi, kTwoPi);
  const double climb_arc = std::abs(dy) / std::tan(p.spiral_climb) / r;
  spiral.sweep = arc + kTwoPi * std::max(0.0, std::ceil((climb_arc - arc) / kTwoPi));
  spiral.length = r * spiral.sweep;
  plan.legs.insert(plan.legs.begin(), spiral);
  plan.start = start;
  plan.spiral = true;
  plan.length += spiral.length;
  return plan;
}

}  // namespace swan
