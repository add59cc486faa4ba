#include "swan/control/autopilot.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "swan/common/rotation.hpp"

namespace swan {

Autopilot::Autopilot(const AttitudeParams& attitude, const SpeedParams& speed, const GuidanceParams& guidance,
                     const MissionParams& mission, const VehicleModelParams& vehicle)
    : attitude_p_(attitude),
      speed_p_(speed),
      guidance_p_(guidance),
      mission_(mission),
      vehicle_(vehicle),
      attitude_(attitude),
      speed_(speed, vehicle),
      hysteresis_(guidance.turn_hysteresis),
      heading_shaper_(attitude.reference, true),
      pitch_shaper_(attitude.reference, false),
      dock_supervisor_(mission.dock, guidance, vehicle) {}

double Autopilot::PitchLimit(double speed) const {
  return MaxPitchAtSpeed(vehicle_, speed, guidance_p_.min_speed_margin * vehicle_.delta_d_max);
}

// Level legs (docs/guidance.md §4.1): near ψ = 0 a nose-up pitch is held by tilting the thrust
// down, which pushes the vehicle down more than the hull's cross-flow lifts it, so the static
// gain from pitch to climb rate is reversed below the level high branch, |ψ| ≲ m g Y_c/(|PG| d2y u²)
// (math.md §7.1, eq. 7.1c: 0.21 rad at 1 m/s). Small depth errors are therefore corrected on the nose-level branch:
// nose slightly down, thrust tilted up. The set-point is small and limited.
double Autopilot::LevelPitch(double height_error, double heave_speed) const {
  const double k = guidance_p_.level_pitch_gain;
  return std::clamp(-k * height_error + guidance_p_.level_heave_gain * heave_speed, -guidance_p_.level_pitch_max,
                    guidance_p_.level_pitch_max);
}

// Straight legs (docs/guidance.md §4.2, math.md §7.1): steady flight at slope γ has a low branch
// (α → 0 on a level line) and a nose-up high branch. Measured-α compensation makes every α an
// equilibrium and lets the hull drift onto the high branch, so legs the low branch can fly get the
// model's pitch for the slope and the level_pitch law about the model's steady heave instead.
double Autopilot::StraightLegPitch(double slope, double height_error, double heave_speed, double speed,
                                   bool& low) const {
  const double alpha = LowBranchAngleOfAttack(vehicle_, slope, speed);
  low = std::abs(slope) <= LowBranchMaxClimb(vehicle_, speed) && std::abs(alpha) <= guidance_p_.low_branch_alpha_max;
  if (!low) return slope;
  const double heave_steady = -speed * std::sin(alpha);  // (u, v) = V (cos α, −sin α)
  return slope + alpha + LevelPitch(height_error, heave_speed - heave_steady);
}

double Autopilot::TurnRadius(double speed) const {
  return MinTurnRadius(vehicle_, guidance_p_.min_speed_margin * vehicle_.delta_d_max, speed, speed_p_.thrust_max);
}

double Autopilot::ClimbLength(double leg_length) const {
  return swan::ClimbLength(leg_length, guidance_p_.level_length);
}

double Autopilot::ClimbSpeed(double flight_path_angle) const {
  return MinClimbSpeed(vehicle_, flight_path_angle, guidance_p_.min_speed_margin * vehicle_.delta_d_max);
}

PlanReport Autopilot::Start(const SensorData& s) {
  attitude_.Reset();
  speed_.Reset();
  hysteresis_.Reset();
  heading_shaper_.Reset();
  pitch_shaper_.Reset();
  leg_ = 0;
  path_s_ = 0.0;
  guide_s_ = 0.0;
  started_ = true;
  hold_ = HoldForce{};
  start_y_ = s.p_0G.y();
  transit_speed_ = mission_.dock.cruise_speed;
  sideslip_ = 0.0;
  angle_of_attack_ = 0.0;
  start_heading_ = s.heading;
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
          ? PathTangentLos(guide_, s.p_0G, steer, lookahead, guidance_p_.depth_lookahead, guidance_p_.path_tangent_lead)
          : PathLos(guide_, s.p_0G, steer, lookahead);
  out.heading_ref = los.heading;
  out.speed_ref = PathSpeedRef(pp, guide_.SegmentTangent(steer.segment));
  // Straight legs the low branch can fly (docs/guidance.md §4.2); the rest keep the vertical LOS
  // with the measured angle of attack (the nose-up branch).
  const Vec3 t =
      guide_.TangentAt(std::min(steer.along + std::max(guidance_p_.path_tangent_lead, 0.0), guide_.length()));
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
    // On the braking leg of a docking predicted holdable (math.md §6.8; a free heading makes no
    // prediction and always counts as holdable) the sideslip is let go: the
    // hull turns onto the course over ground, so that the braking impulse is along the velocity
    // and leaves no sway at the stop (a crabbed hull braked along itself keeps the velocity across
    // it; docs/guidance.md §12.4). Flown on in a current predicted too strong, it keeps crabbing.
    const bool braking = mission_.type == MissionType::kDock && !dock_.legs.empty() &&
                         dock_.legs[static_cast<std::size_t>(leg_)].kind == LegKind::kBraking;
    const PresetHoldPrediction& held = dock_supervisor_.prediction();
    if (braking && (held.evaluated || !mission_.dock.constrained) && held.feasible) beta = 0.0;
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

  double e_heading = hysteresis_.Apply(WrapPi(out.heading_ref - s.heading));
  double e_pitch = pitch_ref - s.pitch;
  const bool manoeuvring = out.phase == AutopilotPhase::kTransit || out.phase == AutopilotPhase::kContour;
  out.target_behind = manoeuvring && std::abs(e_heading) > kPi / 2;
  // The D terms take the heading and pitch rates from the body rates (AttitudeParams::derivative).
  AttitudeRates rates = HeadingPitchRates(s.w_b, s.pitch, s.roll);
  rates.heading_ref = out.heading_ref;
  rates.pitch_ref = pitch_ref;
  const bool holding = hold_.active;  // holding station, or homing onto P0 (math.md §6.6, §6.7)
  if (heading_shaper_.enabled()) ShapeSetPoints(s, out.target_behind, holding, dt, rates, e_heading, e_pitch);
  SpeedOutput sp;
  if (holding) {
    // Holding station (math.md §6.6): the supervisor gives the thrust and the axis directly.
    sp = speed_.Fixed(hold_.thrust);
    out.deflection_ref = DeflectionFromAxisBody(hold_.axis);
    attitude_.Reset();
    speed_.Reset();
  } else if (out.target_behind) {
    // math.md §6.1: target behind: manoeuvring thrust, δr saturated towards sgn(e_φ).
    sp = speed_.Fixed(guidance_p_.behind_thrust);
    out.deflection_ref =
        attitude_.UpdateSaturatedTurn(e_heading > 0.0 ? 1 : -1, e_heading, e_pitch, sp.thrust, dt, &rates);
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

void Autopilot::ShapeSetPoints(const SensorData& s, bool bypass_heading, bool bypass_both, double dt,
                               AttitudeRates& rates, double& e_heading, double& e_pitch) {
  // A model sits on the measured attitude while its block is bypassed, and starts there, so the
  // first manoeuvre is shaped too.
  const bool heading_bypassed = bypass_heading || bypass_both;
  if (heading_bypassed || !heading_shaper_.initialised()) heading_shaper_.Follow(s.heading, rates.heading_rate);
  if (bypass_both || !pitch_shaper_.initialised()) pitch_shaper_.Follow(s.pitch, rates.pitch_rate);
  if (!heading_bypassed) {
    rates.heading_ref = heading_shaper_.Step(rates.heading_ref, dt);
    e_heading = WrapPi(rates.heading_ref - s.heading);
  }
  if (!bypass_both) {
    rates.pitch_ref = pitch_shaper_.Step(rates.pitch_ref, dt);
    e_pitch = rates.pitch_ref - s.pitch;
  }
}

PlanReport CheckMission(const AttitudeParams& attitude, const SpeedParams& speed, const GuidanceParams& guidance,
                        const MissionParams& mission, const VehicleModelParams& vehicle, const Vec3& start) {
  Autopilot a(attitude, speed, guidance, mission, vehicle);
  SensorData s;
  s.p_0G = start;
  return a.Start(s);
}

}  // namespace swan
