// Planning of a mission before it is flown (docs/guidance.md §6, §8.1): the legs, paths and
// corners the autopilot will fly, and whether the vehicle can fly them at the asked speeds.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "swan/common/format.hpp"
#include "swan/control/autopilot.hpp"

namespace swan {
namespace {

PlanReport Ok() { return {PlanStatus::kOk, "ok"}; }

}  // namespace

// Planning-time check of one straight leg flown at `speed`: a steady climb at the leg's
// flight-path angle γ needs pitch γ + α (angle of attack) and the surge speed of math.md §7 for
// that pitch (docs/guidance.md §6).
PlanReport Autopilot::CheckPitch(const Vec3& from, const Vec3& to, double speed, const char* what) const {
  const double horizontal = (ToPlane(to) - ToPlane(from)).norm();
  const double climb = std::atan2(std::abs(to.y() - from.y()), horizontal);
  const double v_needed = ClimbSpeed(climb);
  if (climb < 1e-9 || v_needed <= speed + 1e-12) return Ok();
  const double margin_dd = guidance_p_.min_speed_margin * vehicle_.delta_d_max;
  PlanReport r{PlanStatus::kPitchBeyondLimit, what};
  r.message += Printf(
      " climbs or dives at %.1f deg, but at %.2f m/s the vehicle can climb or dive at most %.1f deg "
      "(pitch limit %.1f deg less the angle of attack %.1f deg",
      RadToDeg(climb), speed, RadToDeg(MaxClimbAngle(vehicle_, speed, margin_dd)), RadToDeg(PitchLimit(speed)),
      RadToDeg(SteadyAngleOfAttack(vehicle_, margin_dd)));
  r.message += Printf(" at delta_d = %.1f deg, min_speed_margin %.2f); it needs at least %.2f m/s", RadToDeg(margin_dd),
                      guidance_p_.min_speed_margin, v_needed);
  return r;
}

PlanReport Autopilot::TooFast(double v, const char* key, double v_top) const {
  PlanReport r{PlanStatus::kSpeedBeyondLimit, key, key};
  r.message += Printf(" = %.2f m/s exceeds the top speed %.2f m/s at thrust_max %.0f N", v, v_top, speed_p_.thrust_max);
  return r;
}

PlanReport Autopilot::Plan(const Vec3& start) {
  const double v_top = MaxSpeedAtThrust(vehicle_, speed_p_.thrust_max, 0.0);
  switch (mission_.type) {
    case MissionType::kOpenLoop: return {PlanStatus::kOk, "open-loop mission: the autopilot gives no set-points"};
    case MissionType::kDock: return PlanDock(start, v_top);
    case MissionType::kWaypoints: return PlanWaypoints(start, v_top);
    case MissionType::kPath: return PlanPath(v_top);
  }
  return {PlanStatus::kInvalidRequest, "unknown mission type"};
}

PlanReport Autopilot::PlanDock(const Vec3& start, double v_top) {
  const DockParams& d = mission_.dock;
  if (d.cruise_speed > v_top) return TooFast(d.cruise_speed, "mission.dock.cruise_speed", v_top);
  dock_ = PlanMissionDocking(d, start, start_heading_, guidance_p_.level_length);
  if (dock_.status != PlanStatus::kOk) {
    PlanReport r{dock_.status, "mission.dock: ", "mission.dock.target"};
    switch (dock_.status) {
      case PlanStatus::kStartInsideTurningCircle:
        r.message += Printf(
            "the start point lies inside the turning circle (R_c = %.2f m) of the requested turn and allow_staging is "
            "false",
            d.circle_radius);
        break;
      case PlanStatus::kNoTermination:
        r.message += Printf(
            "the broken line from the target does not reach the start point (start within about %.1f m of the target) "
            "and allow_staging is false",
            2.0 * PolygonRadius(d.segment_length, d.turn_angle));
        break;
      case PlanStatus::kStartAtTarget: r.message += "the start point coincides with the target; nothing to fly"; break;
      default: r.message += PlanStatusName(dock_.status);
    }
    return r;
  }
  if (dock_.spiral) {
    // The height is changed on the spiral, at its slope and the speed that slope needs.
    const double v_spiral = ClimbSpeed(d.spiral_climb);
    transit_speed_ = std::max(d.cruise_speed, v_spiral);
    if (v_spiral <= v_top) return Ok();
    PlanReport r{PlanStatus::kPitchBeyondLimit, "", "mission.dock.spiral_climb_deg"};
    r.message = Printf(
        "mission.dock: the height change of %.1f m is flown on a spiral at spiral_climb_deg = %.1f deg, which needs "
        "%.2f m/s, more than the top speed %.2f m/s; lower spiral_climb_deg (at most %.1f deg at the top speed)",
        d.target.y() - start.y(), RadToDeg(d.spiral_climb), v_spiral, v_top,
        RadToDeg(MaxClimbAngle(vehicle_, v_top, guidance_p_.min_speed_margin * vehicle_.delta_d_max)));
    return r;
  }
  // The first leg carries the height change. Its speed set-point is raised to what a steady
  // climb (or dive) at the leg's flight-path angle needs (paper §6.2, docs/guidance.md §6).
  const Leg& first = dock_.legs.front();
  const double climb_length = std::max(ClimbLength(first.length), 1e-9);
  transit_speed_ = std::max(d.cruise_speed, ClimbSpeed(FirstLegClimb(dock_, start.y(), guidance_p_.level_length)));
  const Vec2 climb_end = first.from + (first.to - first.from) * (climb_length / std::max(first.length, 1e-9));
  PlanReport r = CheckPitch(start, FromPlane(climb_end, d.target.y()), v_top,
                            "mission.dock: the first leg (to the target's depth)");
  r.key = "mission.dock.target";
  if (r.status != PlanStatus::kOk) {
    r.message += Printf(", more than the top speed %.2f m/s; start further away or nearer the target's depth", v_top);
  }
  return r;
}

PlanReport Autopilot::PlanWaypoints(const Vec3& start, double v_top) const {
  const WaypointsParams& w = mission_.waypoints;
  if (w.points.empty()) {
    return {PlanStatus::kEmptyPath, "mission.waypoints.points is empty", "mission.waypoints.points"};
  }
  if (w.speed > v_top) return TooFast(w.speed, "mission.waypoints.speed", v_top);
  Vec3 from = start;
  for (std::size_t i = 0; i < w.points.size(); ++i) {
    char what[96];
    std::snprintf(what, sizeof what, "mission.waypoints: the leg to point %zu", i);
    PlanReport r = CheckPitch(from, w.points[i], w.speed, what);
    r.key = "mission.waypoints.points[" + std::to_string(i) + "]";
    if (r.status != PlanStatus::kOk) return r;
    from = w.points[i];
  }
  return Ok();
}

PlanReport Autopilot::PlanPath(double v_top) {
  const PathParams& pp = mission_.path;
  if (const double n = Path3::SampleCount(pp); !(n <= kMaxPathSamples)) {
    return {PlanStatus::kInvalidRequest,
            Printf("mission.path: sampled every sample_spacing = %g m it has %.3g points, more than the limit "
                   "of %.0f (a longer sample_spacing or a shorter path)",
                   pp.sample_spacing, n, kMaxPathSamples),
            "mission.path.sample_spacing"};
  }
  const PlanStatus st = Path3::Build(pp, path_);
  const std::string shape_key = pp.kind == PathKind::kHelix ? "mission.path.helix" : "mission.path.points";
  if (st == PlanStatus::kEmptyPath) {
    return {st, "mission.path: fewer than two distinct points, or zero length", shape_key};
  }
  if (st != PlanStatus::kOk) return {st, "mission.path.helix: radius and turns must be positive", shape_key};
  guide_ = path_;
  corner_zones_.clear();
  if (pp.kind == PathKind::kPolyline) {
    if (PlanReport r = PlanCorners(pp); r.status != PlanStatus::kOk) return r;
  }
  if (std::min(pp.speed, pp.speed_max) > v_top) {
    return TooFast(std::min(pp.speed, pp.speed_max), "mission.path.speed", v_top);
  }
  return CheckPathSpeeds(pp, shape_key);
}

// Corners (docs/guidance.md §8.1): each sharp vertex is steered on the arc of the largest radius
// its deviation budget and segments allow; below the turn radius it is refused.
PlanReport Autopilot::PlanCorners(const PathParams& pp) {
  const std::vector<PathCorner> corners = FindCorners(pp.points, pp.corner_turn_min, pp.corner_deviation);
  for (const PathCorner& c : corners) {
    const double v_corner = std::max(PathSpeedRef(pp, c.in), PathSpeedRef(pp, c.out));
    const double r_turn = TurnRadius(v_corner);
    if (c.radius < r_turn) return CornerTooSharp(pp, c, v_corner, r_turn);
  }
  if (!corners.empty()) {
    PathParams filleted = pp;
    filleted.points = FilletCorners(pp.points, corners, pp.sample_spacing);
    if (Path3::Build(filleted, guide_) != PlanStatus::kOk) guide_ = path_;
    for (const PathCorner& c : corners) {
      // The arc starts and ends R tan(θ/2) either side of the vertex.
      const double s_vertex = guide_.Project(c.point).along;
      const double half = c.radius * c.turn / 2.0;
      corner_zones_.emplace_back(s_vertex - half, s_vertex + half + guidance_p_.lookahead);
    }
  }
  return Ok();
}

PlanReport Autopilot::CornerTooSharp(const PathParams& pp, const PathCorner& c, double v_corner, double r_turn) const {
  PlanReport r{PlanStatus::kCornerTooSharp, "", "mission.path.points[" + std::to_string(c.vertex) + "]"};
  const bool by_segments = c.radius_by_segments < c.radius_by_deviation;
  r.message = Printf("mission.path: the corner at point %.0f (%.1f, %.1f, %.1f) turns by %.1f deg",
                     static_cast<double>(c.vertex), c.point.x(), c.point.y(), c.point.z(), RadToDeg(c.turn));
  r.message += Printf(
      "; it needs a turn radius of at least %.2f m (the vehicle's smallest at %.2f m/s within "
      "thrust_max %.0f N and %.1f deg of deflection), but ",
      r_turn, v_corner, speed_p_.thrust_max, RadToDeg(guidance_p_.min_speed_margin * vehicle_.delta_d_max));
  if (by_segments) {
    r.message += Printf(
        "its segments leave room for %.2f m only (an arc of radius R starts R tan(theta/2) before the "
        "point, within half of each segment): make the segments next to it at least %.1f m long",
        c.radius_by_segments, 2.0 * r_turn * std::tan(0.5 * c.turn));
  } else {
    r.message += Printf(
        "within mission.path.corner_deviation = %.2f m of the path the arc may have a radius of %.2f m "
        "only: allow corner_deviation >= %.2f m, or round the corner in the points",
        pp.corner_deviation, c.radius_by_deviation, r_turn * (1.0 - std::cos(0.5 * c.turn)));
  }
  return r;
}

PlanReport Autopilot::CheckPathSpeeds(const PathParams& pp, const std::string& shape_key) const {
  for (int i = 0; i < path_.segment_count(); ++i) {
    const Vec3 t = path_.SegmentTangent(i);
    if (pp.speed_mode == PathSpeedMode::kX0Component && t.x() * pp.speed_max <= pp.speed) {
      PlanReport r{PlanStatus::kSpeedBeyondLimit, "", shape_key};
      r.message = Printf(
          "mission.path: at s = %.1f m the path's direction has an X0 component of %.3g, so holding "
          "%.2f m/s along X0 would need more than speed_max = %.2f m/s along the path",
          path_.arc()[static_cast<std::size_t>(i)], t.x(), pp.speed, pp.speed_max);
      return r;
    }
  }
  for (int i = 0; i < path_.segment_count(); ++i) {
    const Vec3 t = path_.SegmentTangent(i);
    // Surge speed is the along-path speed times cos α; the check uses the along-path speed
    // (the difference is under 3 % at α ≤ 14°).
    const double v = PathSpeedRef(pp, t);
    const double climb = std::asin(std::min(1.0, std::abs(t.y())));
    const double v_needed = ClimbSpeed(climb);
    if (climb > 1e-9 && v_needed > v + 1e-12) {
      const double margin_dd = guidance_p_.min_speed_margin * vehicle_.delta_d_max;
      PlanReport r{PlanStatus::kPitchBeyondLimit, "", shape_key};
      r.message = Printf(
          "mission.path: at s = %.1f m the path climbs or dives at %.1f deg, but at %.2f m/s the "
          "vehicle can climb or dive at most %.1f deg; it needs at least %.2f m/s",
          path_.arc()[static_cast<std::size_t>(i)], RadToDeg(climb), v, RadToDeg(MaxClimbAngle(vehicle_, v, margin_dd)),
          v_needed);
      return r;
    }
  }
  return Ok();
}

}  // namespace swan
