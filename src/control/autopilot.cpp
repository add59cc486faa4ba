#include "swan/control/autopilot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "swan/common/rotation.hpp"

namespace swan {

namespace {



std::string Format(const char* fmt, double a = 0, double b = 0, double c = 0, double d = 0,
                   double e = 0) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d, e);
  return buf;
}

PlanReport Ok() { return {PlanStatus::kOk, "ok"}; }

}  // namespace

Autopilot::Autopilot(const AttitudeParams& attitude, const SpeedParams& speed,
                     const GuidanceParams& guidance, const MissionParams& mission,
                     const VehicleModelParams& vehicle)
    : attitude_p_(attitude),
      speed_p_(speed),
      guidance_p_(guidance),
      mission_(mission),
      vehicle_(vehicle),
      attitude_(attitude),
      speed_(speed, vehicle),
      hysteresis_(guidance.turn_hysteresis),
      dock_supervisor_(mission.dock, guidance, vehicle) {}

double Autopilot::PitchLimit(double speed) const {
  return MaxPitchAtSpeed(vehicle_, speed, guidance_p_.min_speed_margin * vehicle_.delta_d_max);
}

// Level legs (docs/guidance.md §4.1): near ψ = 0 a nose-up pitch is held by tilting the thrust
// down, which pushes the vehicle down more than the hull's cross-flow lifts it, so the static
// gain from pitch to climb rate is reversed for |ψ| below about (m g Y_c/(|PG| d2y u²))²/... .
// Small depth errors are therefore corrected on the nose-level branch: nose slightly down, thrust
// tilted up. The set-point is small and limited.
double Autopilot::LevelPitch(double height_error, double heave_speed) const {
  const double k = guidance_p_.level_pitch_gain;
  return std::clamp(-k * height_error + guidance_p_.level_heave_gain * heave_speed,
                    -guidance_p_.level_pitch_max, guidance_p_.level_pitch_max);
}

// Straight legs (docs/guidance.md §4.2, math.md §7.1): steady flight at slope γ has a low branch
// (α → 0 on a level line) and a nose-up high branch. Measured-α compensation makes every α an
// equilibrium and lets the hull drift onto the high branch, so legs the low branch can fly get the
// model's pitch for the slope and the level_pitch law about the model's steady heave instead.
double Autopilot::StraightLegPitch(double slope, double height_error, double heave_speed, double speed,
                                   bool& low) const {
  const double alpha = LowBranchAngleOfAttack(vehicle_, slope, speed);
  low = std::abs(slope) <= LowBranchMaxClimb(vehicle_, speed) &&
        std::abs(alpha) <= guidance_p_.low_branch_alpha_max;
  if (!low) return slope;
  const double heave_steady = -speed * std::sin(alpha);  // (u, v) = V (cos α, −sin α)
  return slope + alpha + LevelPitch(height_error, heave_speed - heave_steady);
}

double Autopilot::TurnRadius(double speed) const {
  return MinTurnRadius(vehicle_, guidance_p_.min_speed_margin * vehicle_.delta_d_max, speed, speed_p_.thrust_max);
}

double Autopilot::ClimbLength(double leg_length) const {
  return leg_length - std::min(guidance_p_.level_length, 0.5 * leg_length);
}

double Autopilot::ClimbSpeed(double flight_path_angle) const {
  return MinClimbSpeed(vehicle_, flight_path_angle, guidance_p_.min_speed_margin * vehicle_.delta_d_max);
}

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
  r.message += Format(
      " climbs or dives at %.1f deg, but at %.2f m/s the vehicle can climb or dive at most %.1f deg "
      "(pitch limit %.1f deg less the angle of attack %.1f deg",
      RadToDeg(climb), speed, RadToDeg(MaxClimbAngle(vehicle_, speed, margin_dd)),
      RadToDeg(PitchLimit(speed)), RadToDeg(SteadyAngleOfAttack(vehicle_, margin_dd)));
  r.message += Format(" at delta_d = %.1f deg, min_speed_margin %.2f); it needs at least %.2f m/s",
                      RadToDeg(margin_dd), guidance_p_.min_speed_margin, v_needed);
  return r;
}

PlanReport Autopilot::Plan(const Vec3& start) {
  const double v_top = MaxSpeedAtThrust(vehicle_, speed_p_.thrust_max, 0.0);
  auto too_fast = [&](double v, const char* key) {
    PlanReport r{PlanStatus::kSpeedBeyondLimit, key, key};
    r.message += Format(" = %.2f m/s exceeds the top speed %.2f m/s at thrust_max %.0f N", v, v_top,
                        speed_p_.thrust_max);
    return r;
  };
  switch (mission_.type) {
    case MissionType::kOpenLoop:
      return {PlanStatus::kOk, "open-loop mission: the autopilot gives no set-points"};
    case MissionType::kDock: {
      const DockParams& d = mission_.dock;
      if (d.cruise_speed > v_top) return too_fast(d.cruise_speed, "mission.dock.cruise_speed");
      dock_ = PlanDocking(d, start);
      if (dock_.status != PlanStatus::kOk) {
        PlanReport r{dock_.status, "mission.dock: ", "mission.dock.target"};
        switch (dock_.status) {
          case PlanStatus::kStartInsideTurningCircle:
            r.message += Format("the start point lies inside the turning circle (R_c = %.2f m) of the requested turn and allow_staging is false", d.circle_radius);
            break;
          case PlanStatus::kNoTermination:
            r.message += Format("the broken line from the target does not reach the start point (start within about %.1f m of the target) and allow_staging is false", 2.0 * PolygonRadius(d.segment_length, d.turn_angle));
            break;
          case PlanStatus::kStartAtTarget:
            r.message += "the start point coincides with the target; nothing to fly";
            break;
          default:
            r.message += PlanStatusName(dock_.status);
        }
        return r;
      }
      // The first leg carries the height change. Its speed set-point is raised to what a steady
      // climb (or dive) at the leg's flight-path angle needs (paper §6.2, docs/guidance.md §6).
      const Leg& first = dock_.legs.front();
      const double climb_length = std::max(ClimbLength(first.length), 1e-9);
      const double climb = std::atan2(std::abs(d.target.y() - start.y()), climb_length);
      transit_speed_ = std::max(d.cruise_speed, ClimbSpeed(climb));
      const Vec2 climb_end = first.from + (first.to - first.from) * (climb_length / std::max(first.length, 1e-9));
      PlanReport r = CheckPitch(start, FromPlane(climb_end, d.target.y()), v_top,
                                "mission.dock: the first leg (to the target's depth)");
      r.key = "mission.dock.target";
      if (r.status != PlanStatus::kOk) {
        r.message += Format(", more than the top speed %.2f m/s; start further away or nearer the target's depth", v_top);
      }
      return r;
    }
    case MissionType::kWaypoints: {
      const WaypointsParams& w = mission_.waypoints;
      if (w.points.empty()) {
        return {PlanStatus::kEmptyPath, "mission.waypoints.points is empty", "mission.waypoints.points"};
      }
      if (w.speed > v_top) return too_fast(w.speed, "mission.waypoints.speed");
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
    case MissionType::kPath: {
      const PathParams& pp = mission_.path;
      if (const double n = Path3::SampleCount(pp); !(n <= kMaxPathSamples)) {
        return {PlanStatus::kInvalidRequest,
                Format("mission.path: sampled every sample_spacing = %g m it has %.3g points, more than the limit "
                       "of %.0f (a longer sample_spacing or a shorter path)", pp.sample_spacing, n, kMaxPathSamples),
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
        // Corners (docs/guidance.md §8.1): each sharp vertex is steered on the arc of the largest
        // radius its deviation budget and segments allow; below the turn radius it is refused.
        const std::vector<PathCorner> corners = FindCorners(pp.points, pp.corner_turn_min, pp.corner_deviation);
        for (const PathCorner& c : corners) {
          const double v_corner = std::max(PathSpeedRef(pp, c.in), PathSpeedRef(pp, c.out));
          const double r_turn = TurnRadius(v_corner);
          if (c.radius >= r_turn) continue;
          PlanReport r{PlanStatus::kCornerTooSharp, "", "mission.path.points[" + std::to_string(c.vertex) + "]"};
          const bool by_segments = c.radius_by_segments < c.radius_by_deviation;
          r.message = Format(
              "mission.path: the corner at point %.0f (%.1f, %.1f, %.1f) turns by %.1f deg", c.vertex,
              c.point.x(), c.point.y(), c.point.z(), RadToDeg(c.turn));
          r.message += Format(
              "; it needs a turn radius of at least %.2f m (the vehicle's smallest at %.2f m/s within "
              "thrust_max %.0f N and %.1f deg of deflection), but ",
              r_turn, v_corner, speed_p_.thrust_max,
              RadToDeg(guidance_p_.min_speed_margin * vehicle_.delta_d_max));
          if (by_segments) {
            r.message += Format(
                "its segments leave room for %.2f m only (an arc of radius R starts R tan(theta/2) before the "
                "point, within half of each segment): make the segments next to it at least %.1f m long",
                c.radius_by_segments, 2.0 * r_turn * std::tan(0.5 * c.turn));
          } else {
            r.message += Format(
                "within mission.path.corner_deviation = %.2f m of the path the arc may have a radius of %.2f m "
                "only: allow corner_deviation >= %.2f m, or round the corner in the points",
                pp.corner_deviation, c.radius_by_deviation, r_turn * (1.0 - std::cos(0.5 * c.turn)));
          }
          return r;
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
      }
      if (std::min(pp.speed, pp.speed_max) > v_top) return too_fast(std::min(pp.speed, pp.speed_max), "mission.path.speed");
      for (int i = 0; i < path_.segment_count(); ++i) {
        const Vec3 t = path_.SegmentTangent(i);
        if (pp.speed_mode == PathSpeedMode::kX0Component && t.x() * pp.speed_max <= pp.speed) {
          PlanReport r{PlanStatus::kSpeedBeyondLimit, "", shape_key};
          r.message = Format(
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
          r.message = Format(
              "mission.path: at s = %.1f m the path climbs or dives at %.1f deg, but at %.2f m/s the "
              "vehicle can climb or dive at most %.1f deg; it needs at least %.2f m/s",
              path_.arc()[static_cast<std::size_t>(i)], RadToDeg(climb), v,
              RadToDeg(MaxClimbAngle(vehicle_, v, margin_dd)), v_needed);
          return r;
        }
      }
      return Ok();
    }
  }
  return {PlanStatus::kInvalidRequest, "unknown mission type"};
}

PlanReport Autopilot::Start(const SensorData& s) {
  attitude_.Reset();
  speed_.Reset();
  hysteresis_.Reset();
  leg_ = 0;
  path_s_ = 0.0;
  guide_s_ = 0.0;
  started_ = true;
  hold_ = HoldForce{};
  start_y_ = s.p_0G.y();
  transit_speed_ = mission_.dock.cruise_speed;
  sideslip_ = 0.0;
  angle_of_attack_ = 0.0;
  report_ = Plan(s.p_0G);
  dock_supervisor_.Start(start_y_, transit_speed_);
  state_ = report_.status == PlanStatus::kOk ? MissionState::kRunning : MissionState::kFailed;
  if (state_ == MissionState::kFailed) {
    phase_ = AutopilotPhase::kDone;
  } else if (mission_.type == MissionType::kOpenLoop) {
    phase_ = AutopilotPhase::kIdle;
  } else if (mission_.type == MissionType::kPath) {
    phase_ = AutopilotPhase::kContour;
    path_s_ = path_.Project(s.p_0G).along;
    guide_s_ = guide_.Project(s.p_0G).along;
  } else {
    phase_ = AutopilotPhase::kTransit;
  }
  return report_;
}

void Autopilot::UpdateDock(const SensorData& s, double dt, AutopilotOutput& out) {
  const DockingTick tick = dock_supervisor_.Update(s, dt, dock_, *this, out);
  climbing_ = tick.climbing;
  if (tick.reset_speed_integral) speed_.Reset();
  hold_ = tick.hold;
  leg_ = dock_supervisor_.leg();
  state_ = dock_supervisor_.state();
  if (state_ == MissionState::kFailed) phase_ = AutopilotPhase::kDone;
}

void Autopilot::UpdateWaypoints(const SensorData& s, AutopilotOutput& out) {
  const WaypointsParams& w = mission_.waypoints;
  const Vec3& target = w.points[static_cast<std::size_t>(leg_)];
  const LosSetpoint los = LosToPoint(s.p_0G, target);
  out.heading_ref = los.heading;
  out.pitch_ref = los.pitch;
  out.speed_ref = w.speed;
  out.phase = AutopilotPhase::kTransit;
  if (leg_ > 0) {
    const Vec2 a = ToPlane(w.points[static_cast<std::size_t>(leg_ - 1)]);
    const Vec2 b = ToPlane(target);
    if ((b - a).norm() > 1e-9) out.cross_track = TrackSegment(ToPlane(s.p_0G), a, b, guidance_p_.lookahead).cross_track;
  }
  if ((s.p_0G - target).norm() <= w.acceptance) {
    if (leg_ + 1 == static_cast<int>(w.points.size())) {
      state_ = MissionState::kComplete;
      phase_ = AutopilotPhase::kDone;
    } else {
      ++leg_;
    }
  }
}

void Autopilot::UpdatePath(const SensorData& s, AutopilotOutput& out) {
  const PathParams& pp = mission_.path;
  const double window = 2.0 * guidance_p_.lookahead + 5.0;
  // Deviation and progress are measured on the mission's path; the guidance steers on guide_,
  // the same path with its sharp corners replaced by arcs (docs/guidance.md §8.1).
  const PathProjection proj = path_.ProjectNear(s.p_0G, path_s_, window);
  path_s_ = proj.along;
  const PathProjection steer = guide_.ProjectNear(s.p_0G, guide_s_, window);
  guide_s_ = steer.along;
  double lookahead = guidance_p_.lookahead;
  for (const Vec2& zone : corner_zones_) {
    if (steer.along >= zone.x() && steer.along <= zone.y()) lookahead = std::min(lookahead, pp.corner_lookahead);
  }
  const LosSetpoint los =
      guidance_p_.path_tangent_los
          ? PathTangentLos(guide_, s.p_0G, steer, lookahead, guidance_p_.depth_lookahead,
                           guidance_p_.path_tangent_lead)
          : PathLos(guide_, s.p_0G, steer, lookahead);
  out.heading_ref = los.heading;
  out.speed_ref = PathSpeedRef(pp, guide_.SegmentTangent(steer.segment));
  // Straight legs the low branch can fly (docs/guidance.md §4.2); the rest keep the vertical LOS
  // with the measured angle of attack (the nose-up branch).
  const Vec3 t = guide_.TangentAt(std::min(steer.along + std::max(guidance_p_.path_tangent_lead, 0.0), guide_.length()));
  bool low = false;
  const double slope = std::asin(std::clamp(t.y(), -1.0, 1.0));
  const double level_pitch = StraightLegPitch(slope, steer.closest.y() - s.p_0G.y(), s.v_b.y(), out.speed_ref, low);
  out.pitch_ref = low ? level_pitch : los.pitch;
  climbing_ = !low;
  out.cross_track = proj.distance;
  out.phase = AutopilotPhase::kContour;
  leg_ = path_.SourceIndex(proj.segment);
  if (path_s_ >= path_.length() - guidance_p_.acceptance) {
    state_ = MissionState::kComplete;
    phase_ = AutopilotPhase::kDone;
  }
}

// Sideslip β = φ − χ and angle of attack α = ψ − γ from the measured velocity over ground,
// low-pass filtered (docs/guidance.md §4.1). Moving slowly or backwards the angles are not
// defined, and the estimates decay to zero.
void Autopilot::UpdateSlip(const SensorData& s, double dt, bool climbing) {
  const Vec3 v_0 = GroundVelocityWorld(s);
  const double horizontal = std::hypot(v_0.x(), v_0.z());
  double beta = 0.0;
  double alpha = 0.0;
  if (guidance_p_.slip_compensation && s.v_b.x() > guidance_p_.slip_min_speed &&
      horizontal > guidance_p_.slip_min_speed) {
    beta = WrapPi(s.heading - std::atan2(-v_0.z(), v_0.x()));
    // Level legs fly the α = 0 equilibrium (thrust axis along the hull); the nose-up branch of a
    // climb is left once the climb ends (docs/guidance.md §4.1).
    if (climbing) alpha = s.pitch - std::atan2(v_0.y(), horizontal);
  }
  const double k = 1.0 - std::exp(-dt / guidance_p_.slip_filter_time);
  sideslip_ += k * (beta - sideslip_);
  angle_of_attack_ += k * (alpha - angle_of_attack_);
}

AutopilotOutput Autopilot::Update(const SensorData& s, double dt) {
  AutopilotOutput out;
  dt = dt > 0.0 ? dt : 0.0;
  if (!started_ || phase_ == AutopilotPhase::kIdle || phase_ == AutopilotPhase::kDone) {
    out.state = state_;
    out.phase = started_ ? phase_ : AutopilotPhase::kIdle;
    out.leg = leg_;
    return out;
  }
  switch (mission_.type) {
    case MissionType::kDock: UpdateDock(s, dt, out); break;
    case MissionType::kWaypoints: UpdateWaypoints(s, out); break;
    case MissionType::kPath: UpdatePath(s, out); break;
    case MissionType::kOpenLoop: break;
  }
  if (phase_ == AutopilotPhase::kDone) {  // the mission ended on this step: thrust off
    AutopilotOutput done;
    done.heading_ref = out.heading_ref;
    done.pitch_ref = out.pitch_ref;
    done.leg = leg_;
    done.state = state_;
    done.phase = phase_;
    return done;
  }
  phase_ = out.phase;

  // The guidance laws above give a course χ* and a flight-path angle γ*. The attitude loops act
  // on heading and pitch, so the filtered sideslip and angle of attack are added:
  // φ* = χ* + β, ψ* = γ* + α (docs/guidance.md §4.1). While holding P0 the heading is held along
  // the docking axis and the pitch level.
  UpdateSlip(s, dt, climbing_);
  out.course_ref = out.heading_ref;
  out.flight_path_ref = out.pitch_ref;
  out.sideslip = sideslip_;
  out.angle_of_attack = angle_of_attack_;
  if (out.phase != AutopilotPhase::kHolding) {
    out.heading_ref = WrapPi(out.heading_ref + sideslip_);
    out.pitch_ref += angle_of_attack_;
  }

  // Pitch set-point limited by what the current forward speed can hold (math.md §7).
  const double u = s.v_b.x();
  const double pitch_ref = ClampPitch(out.pitch_ref, PitchLimit(std::max(u, 0.0)));
  out.pitch_limited = pitch_ref != out.pitch_ref;
  out.pitch_ref = pitch_ref;

  const double e_heading = hysteresis_.Apply(WrapPi(out.heading_ref - s.heading));
  const double e_pitch = pitch_ref - s.pitch;
  const bool manoeuvring = out.phase == AutopilotPhase::kTransit || out.phase == AutopilotPhase::kContour;
  out.target_behind = manoeuvring && std::abs(e_heading) > kPi / 2;
  // The D terms take the heading and pitch rates from the body rates (AttitudeParams::derivative).
  AttitudeRates rates = HeadingPitchRates(s.w_b, s.pitch, s.roll);
  rates.heading_ref = out.heading_ref;
  rates.pitch_ref = pitch_ref;
  SpeedOutput sp;
  if (out.phase == AutopilotPhase::kHolding && hold_.active) {
    // Holding station (math.md §6.6): the supervisor gives the thrust and the axis directly.
    sp = speed_.Fixed(hold_.thrust);
    out.deflection_ref = DeflectionFromAxisBody(hold_.axis);
    attitude_.Reset();
    speed_.Reset();
  } else if (out.target_behind) {
    // math.md §6.1: target behind: manoeuvring thrust, δr saturated towards sgn(e_φ).
    sp = speed_.Fixed(guidance_p_.behind_thrust);
    out.deflection_ref = attitude_.UpdateSaturatedTurn(e_heading > 0.0 ? 1 : -1, e_heading, e_pitch, sp.thrust, dt, &rates);
  } else {
    sp = speed_.Update(out.speed_ref, u, dt);
    out.deflection_ref = attitude_.Update(e_heading, e_pitch, sp.thrust, dt, &rates);
  }
  out.thrust_ref = sp.thrust;
  out.prop_speed_ref = sp.prop_speed;
  out.leg = leg_;
  out.dock_retries = dock_supervisor_.retries();
  out.state = state_;
  return out;
}

PlanReport CheckMission(const AttitudeParams& attitude, const SpeedParams& speed,
                        const GuidanceParams& guidance, const MissionParams& mission,
                        const VehicleModelParams& vehicle, const Vec3& start) {
  Autopilot a(attitude, speed, guidance, mission, vehicle);
  SensorData s;
  s.p_0G = start;
  return a.Start(s);
}

}  // namespace swan
