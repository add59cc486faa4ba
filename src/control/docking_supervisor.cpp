#include "swan/control/docking_supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "swan/common/rotation.hpp"
#include "swan/control/attitude.hpp"
#include "swan/control/autopilot.hpp"

namespace swan {

namespace {

constexpr double kHoldGain = 0.5;           // [1/s] speed set-point per metre of along-track error when holding
constexpr double kBackOffSpeedRatio = 0.5;  // reverse speed while backing off, times cruise speed
// Cross-axis drift monitor while stopping at P0 (docs/guidance.md §5, "Current", §12.12): the
// drift over ground is low-pass filtered with this time constant, and a drift above the speed
// tolerance that lasts kDriftWindow without docking means a current across the axis that cannot
// be held; with no current estimated, a drift that lasts kSwayWindow is the vehicle's own sway
// left from the approach, and ends the stop with a re-approach.
constexpr double kDriftFilterTime = 3.0;    // [s]
constexpr double kDriftWindow = 12.0;       // [s]
constexpr double kSwayWindow = 3.0;         // [s]
constexpr double kDriftRange = 3.0;         // the monitor runs within this many braking-leg lengths of P0
constexpr double kPredictHeightBand = 1.0;  // [m] the preset-hold prediction waits for the target's height within this
constexpr double kSpiralHeightBand = 0.5;   // [m] the spiral has reached the target's height within this
constexpr double kSpiralExitWindow = 0.5;   // [rad] the exit angle counts as passed this far after it
// At rest after a failed hold, exact also refuses a cross current beyond the limit by this many
// sigmas of the estimate, even when it is not 2 sigmas from zero (math.md §6.8).
constexpr double kRestRefusalSigmas = 1.0;
}  // namespace

DockingSupervisor::DockingSupervisor(const DockParams& dock, const GuidanceParams& guidance,
                                     const VehicleModelParams& vehicle)
    : d_(dock), preset_(dock.constrained), g_(guidance), vehicle_(vehicle) {}

void DockingSupervisor::Start(double start_y, double transit_speed) {
  state_ = MissionState::kRunning;
  leg_ = 0;
  arc_progress_ = 0.0;
  arc_angle_prev_ = 0.0;
  start_y_ = start_y;
  transit_speed_ = transit_speed;
  retries_ = 0;
  backing_off_ = false;
  drift_ = 0.0;
  stop_time_ = 0.0;
  holding_ = false;
  homing_ = false;
  homing_time_ = 0.0;
  aligning_ = false;
  align_time_ = 0.0;
  vector_reverse_ = false;
  aim_valid_ = false;
  aim_prev_ = 0.0;
  aim_rate_ = 0.0;
  hold_time_ = 0.0;
  outside_time_ = 0.0;
  hold_heading_ = 0.0;
  hold_sign_ = 1.0;
  hold_offset_ = 0.0;
  d_.constrained = preset_;
  prediction_ = {};
  spiral_level_ = false;
  failure_[0] = '\0';
  note_[0] = '\0';
}

bool DockingSupervisor::Docked(const SensorData& s, const DockingPlan& plan) const {
  const DockParams& d = d_;
  if ((s.p_0G - d.target).norm() > d.arrival_position()) return false;
  if (s.v_b.norm() > d.arrival_speed()) return false;
  if (d.constrained && std::abs(WrapPi(s.heading - plan.final_heading)) > d.arrival_heading()) return false;
  return true;
}

DockingTick DockingSupervisor::Update(const SensorData& s, double dt, const DockingPlan& plan, const Autopilot& ap,
                                      AutopilotOutput& out) {
  DockingTick tick;
  const double y_d = d_.target.y();
  // Vertical LOS in the target's plane: flight-path angle γ* = −atan(e_y/Δ_v) (all legs but
  // the first are at y = y_d).
  // Level legs: either the vertical LOS γ* = atan(e_y/Δ_v) flown with the angle-of-attack
  // compensation (the nose-up branch, as on a path; docs/guidance.md §11), or the small
  // nose-down law of docs/guidance.md §4.1.
  const bool level_los = g_.level_depth_los;
  const double depth_pitch =
      level_los ? std::atan2(y_d - s.p_0G.y(), g_.depth_lookahead) : ap.LevelPitch(y_d - s.p_0G.y(), s.v_b.y());
  const LegTick t{s, plan, ap, plan.legs[static_cast<std::size_t>(leg_)], ToPlane(s.p_0G), y_d, depth_pitch, dt};
  tick.climbing = level_los;
  const bool last = leg_ + 1 == static_cast<int>(plan.legs.size());
  bool advance = false;
  out.speed_ref = d_.cruise_speed;
  // Preset heading: whether φ0 can be held in the estimated current is decided once, on the
  // braking leg while the vehicle still moves (the current is observable) and at the target's
  // height (on a climb the filter reads part of the heave as current) (math.md §6.8).
  const bool level = std::abs(y_d - s.p_0G.y()) <= kPredictHeightBand;
  const bool moving = s.v_b.norm() >= d_.creep_speed && !holding_ && !backing_off_ && !homing_ && !aligning_;
  const bool on_axis = t.leg.kind == LegKind::kBraking && level && moving;
  if (on_axis && d_.constrained && !prediction_.evaluated && !CheckPresetHold(s, plan, false)) return tick;
  switch (t.leg.kind) {
    case LegKind::kTransit: advance = FlyTransit(t, out, tick); break;
    case LegKind::kLine: advance = FlyLine(t, out, tick); break;
    case LegKind::kArc: advance = FlyArc(t, out); break;
    case LegKind::kBraking: FlyBraking(t, out, tick); break;
    case LegKind::kSpiral: advance = FlySpiral(t, out, tick); break;
  }
  if (advance && !last) {
    ++leg_;
    const Leg& next = plan.legs[static_cast<std::size_t>(leg_)];
    if (next.kind == LegKind::kArc) {
      arc_progress_ = 0.0;
      arc_angle_prev_ = Bearing(next.from - next.centre);
    }
  }
  return tick;
}

bool DockingSupervisor::FlyTransit(const LegTick& t, AutopilotOutput& out, DockingTick& tick) const {
  const SensorData& s = t.s;
  const SegmentTrack tr = TrackSegment(t.q, t.leg.from, t.leg.to, g_.lookahead);
  const LosSetpoint los = LosToPoint(s.p_0G, FromPlane(t.leg.to, t.y_d));
  out.heading_ref = los.heading;
  // Vertical LOS along the straight 3-D line from the leg's start (the start height on the
  // first leg) to its end at y_d: γ* = γ_line − atan(e_y/Δ_v).
  // The line reaches y_d level_length before the leg's end; the rest is flown level.
  const double y_from = leg_ == 0 ? start_y_ : t.y_d;
  const double climb_length = std::max(t.ap.ClimbLength(tr.length), 1e-9);
  const double frac = std::clamp(tr.along / climb_length, 0.0, 1.0);
  const double y_line = y_from + (t.y_d - y_from) * frac;
  const double gamma_line = frac < 1.0 ? std::atan2(t.y_d - y_from, climb_length) : 0.0;
  out.pitch_ref = frac < 1.0 ? gamma_line + std::atan2(y_line - s.p_0G.y(), g_.depth_lookahead) : t.depth_pitch;
  out.speed_ref = leg_ == 0 && frac < 1.0 ? transit_speed_ : d_.cruise_speed;
  tick.climbing = g_.level_depth_los || std::abs(gamma_line) > 1e-6;
  out.cross_track = tr.cross_track;
  out.phase = AutopilotPhase::kTransit;
  return (t.leg.to - t.q).norm() <= g_.acceptance || tr.along >= tr.length - g_.acceptance;
}

// The height-change spiral (docs/guidance.md §5.1): the circle is tracked as an arc while the
// vertical LOS to the target's height, γ* = atan(e_y/Δ_v), is flown with its slope capped at the
// spiral's angle, at the speed that climb needs. At the height the vehicle slows to the cruise
// speed, holds the height and leaves the circle where its tangent points along the next leg.
bool DockingSupervisor::FlySpiral(const LegTick& t, AutopilotOutput& out, DockingTick& tick) {
  const ArcTrack at = TrackArc(t.q, t.leg.centre, t.leg.radius, t.leg.turn, g_.lookahead);
  out.heading_ref = at.heading_ref;
  out.cross_track = at.cross_track;
  out.phase = AutopilotPhase::kTransit;
  const double e_y = t.y_d - t.s.p_0G.y();
  if (std::abs(e_y) <= kSpiralHeightBand) spiral_level_ = true;
  if (!spiral_level_) {
    out.pitch_ref = std::clamp(std::atan2(e_y, g_.depth_lookahead), -t.leg.climb, t.leg.climb);
    out.speed_ref = transit_speed_;
    tick.climbing = true;
    return false;
  }
  out.pitch_ref = t.depth_pitch;
  out.speed_ref = d_.cruise_speed;
  const double past = t.leg.turn * WrapPi(at.angle - Bearing(t.leg.to - t.leg.centre));
  return past >= 0.0 && past < kSpiralExitWindow;
}

bool DockingSupervisor::FlyLine(const LegTick& t, AutopilotOutput& out, DockingTick& tick) const {
  const SegmentTrack tr = TrackSegment(t.q, t.leg.from, t.leg.to, g_.lookahead);
  out.heading_ref = tr.heading_ref;
  out.pitch_ref = t.depth_pitch;
  if (t.leg.approach) {
    // Final approach: leave the nose-up branch (α̂ decays) and fly the α = 0 branch at the
    // approach speed, so that no heave velocity is left when the vehicle stops.
    // The pitch-down happens at the cruise speed over the first third of the approach (the
    // hull turns into the velocity vector), then the speed is ramped down to the approach
    // speed over the second third.
    out.pitch_ref = t.ap.LevelPitch(t.y_d - t.s.p_0G.y(), t.s.v_b.y());
    const double f = std::clamp(3.0 * tr.along / std::max(tr.length, 1e-9) - 1.0, 0.0, 1.0);
    out.speed_ref = d_.cruise_speed + (d_.approach_speed - d_.cruise_speed) * f;
    tick.climbing = false;
  }
  out.cross_track = tr.cross_track;
  out.phase = AutopilotPhase::kContour;
  return tr.along >= tr.length - g_.acceptance;
}

bool DockingSupervisor::FlyArc(const LegTick& t, AutopilotOutput& out) {
  const ArcTrack at = TrackArc(t.q, t.leg.centre, t.leg.radius, t.leg.turn, g_.lookahead);
  arc_progress_ += WrapPi(t.leg.turn * (at.angle - arc_angle_prev_));
  arc_angle_prev_ = at.angle;
  out.heading_ref = at.heading_ref;
  out.pitch_ref = t.depth_pitch;
  out.cross_track = at.cross_track;
  out.phase = AutopilotPhase::kContour;
  return arc_progress_ >= t.leg.sweep - g_.acceptance / t.leg.radius;
}

void DockingSupervisor::FlyBraking(const LegTick& t, AutopilotOutput& out, DockingTick& tick) {
  // A shorter lookahead on the short braking leg: the cross-track error must be gone before
  // the vehicle stops, since there is no lateral authority at rest.
  const double lookahead = std::min(g_.lookahead, t.leg.length);
  const SegmentTrack tr = TrackSegment(t.q, t.leg.from, t.leg.to, lookahead);
  const double s_rem = tr.length - tr.along;
  out.heading_ref = tr.heading_ref;
  out.pitch_ref = t.ap.LevelPitch(t.y_d - t.s.p_0G.y(), t.s.v_b.y());
  tick.climbing = false;
  out.cross_track = tr.cross_track;
  if (holding_) {
    Hold(t.s, t.plan, t.dt, tr.course, out, tick);
  } else if (backing_off_) {
    // Reverse along the axis to reapproach_length behind P0 (P1 if that is farther); moving
    // backwards the cross-track law flips sign.
    out.heading_ref = WrapPi(tr.course + std::atan(tr.cross_track / lookahead));
    out.speed_ref = -kBackOffSpeedRatio * d_.cruise_speed;
    out.phase = AutopilotPhase::kBraking;
    if (s_rem >= std::max(tr.length, d_.reapproach_length)) backing_off_ = false;
  } else if (homing_) {
    Home(t.s, t.plan, t.dt, tr.course, out, tick);
  } else if (aligning_) {
    Align(t.s, t.plan, t.dt, tr.course, out, tick);
  } else {
    Stop(t, tr, lookahead, out, tick);
  }
}

void DockingSupervisor::Stop(const LegTick& t, const SegmentTrack& tr, double lookahead, AutopilotOutput& out,
                             DockingTick& tick) {
  const SensorData& s = t.s;
  const DockParams& d = d_;
  const double s_rem = tr.length - tr.along;
  // The paper's geometry brakes from the cruise speed; an approach leg, and every re-approach, from
  // the approach speed.
  const double v_brake = d.approach_length > 0.0 || retries_ > 0 ? d.approach_speed : d.cruise_speed;
  // math.md §6.4: v_ref = v0 sqrt(s_rem/R_b) down to the creep speed, then a gentle hold.
  const double stop_zone = 0.5 * d.position_tolerance;
  const double creep_hold =
      std::abs(s_rem) < stop_zone ? 0.0 : std::clamp(kHoldGain * s_rem, -d.creep_speed, d.creep_speed);
  out.speed_ref =
      s_rem > stop_zone ? std::max(d.creep_speed, v_brake * std::sqrt(std::min(1.0, s_rem / tr.length))) : creep_hold;
  // Creeping backwards to P0 (after an overshoot, or pushed past it by a current) the
  // cross-track law flips sign, as when backing off.
  // The same while the propeller brakes (reversed thrust): a hull turned towards the axis
  // would then be pushed away from it.
  if (out.speed_ref < 0.0 || s.prop_speed < 0.0)
    out.heading_ref = WrapPi(tr.course + std::atan(tr.cross_track / lookahead));
  out.phase = AutopilotPhase::kBraking;
  // Drift across the axis while stopping: at rest the only lateral force, the deflected
  // thrust, also turns the vehicle, so a current across the axis carries it off sideways
  // (docs/guidance.md §5, "Current").
  const Vec3 v_0 = GroundVelocityWorld(s);
  const double drift = Vec2(v_0.x(), -v_0.z()).dot(LeftNormal(tr.course));
  // Only near P0: a vehicle swept far off by a current stronger than it is not "stopping".
  if (s_rem <= stop_zone && (t.q - t.leg.to).norm() <= kDriftRange * tr.length) {
    drift_ += (1.0 - std::exp(-t.dt / kDriftFilterTime)) * (drift - drift_);
    stop_time_ += t.dt;
  } else {
    drift_ = 0.0;
    stop_time_ = 0.0;
  }
  if (Docked(s, t.plan)) {
    Arrive(s, t.plan, tr.course, out, tick);  // hold station from here on (math.md §6.6)
  } else if (!d.constrained && std::abs(s_rem) <= stop_zone) {
    // A free final heading lets the hull turn where the force is wanted: home onto P0 from here
    // (math.md §6.7) instead of stopping on the axis.
    homing_ = true;
    homing_time_ = 0.0;
    hold_heading_ = s.heading;
    hold_sign_ = s.prop_speed < 0.0 ? -1.0 : 1.0;
    vector_reverse_ = false;
    aim_valid_ = false;
    drift_ = 0.0;
    stop_time_ = 0.0;
    Home(s, t.plan, t.dt, tr.course, out, tick);
  } else if (std::abs(s_rem) <= stop_zone && s.v_b.norm() <= d.arrival_speed()) {
    Stopped(t, tr, out, tick);
  } else if (const bool own_sway = !EstimatedCrossCurrent(s, tr.course).present;
             std::abs(drift_) > d.speed_tolerance && stop_time_ >= (own_sway ? kSwayWindow : kDriftWindow)) {
    Drifted(t, tr, own_sway);
  }
}

void DockingSupervisor::Stopped(const LegTick& t, const SegmentTrack& tr, AutopilotOutput& out, DockingTick& tick) {
  const SensorData& s = t.s;
  drift_ = 0.0;
  stop_time_ = 0.0;
  if ((s.p_0G - d_.target).norm() <= d_.arrival_position()) {
    // Within the position tolerance, the heading off φ0: the preset hold turns the hull at rest
    // first (docs/guidance.md §12.12).
    aligning_ = true;
    align_time_ = 0.0;
    outside_time_ = 0.0;
    tick.reset_speed_integral = true;
    Align(s, t.plan, t.dt, tr.course, out, tick);
    return;
  }
  // Outside the position tolerance: there is no authority across the axis at rest, so back off
  // and approach again, a bounded number of times.
  BackOffAtRest(s, t.plan, tr.course);
}

void DockingSupervisor::BackOffAtRest(const SensorData& s, const DockingPlan& plan, double course) {
  // The current estimated at rest may show first that φ0 cannot be held; the policy then refuses
  // the docking or gives the heading up, and the next tick homes.
  if (!CheckPresetHold(s, plan, true)) return;  // refused
  if (!d_.constrained) return;                  // released: homing from the next tick
  backing_off_ = Retry(s, plan, course);
}

void DockingSupervisor::Drifted(const LegTick& t, const SegmentTrack& tr, bool own_sway) {
  // Drifting across the axis while stopping: a current that φ0 cannot hold is refused or given up
  // (policy), and flown on with it (attempt) the docking fails naming it; the vehicle's own sway
  // left from the approach gets a re-approach, whose straight run-in at the approach speed leaves
  // none (docs/guidance.md §12.12).
  if (!CheckPresetHold(t.s, t.plan, true)) return;  // refused
  if (!d_.constrained) return;                      // released: homing from the next tick
  if (own_sway && retries_ < kMaxDockRetries) {
    ++retries_;
    backing_off_ = true;
    drift_ = 0.0;
    stop_time_ = 0.0;
    return;
  }
  state_ = MissionState::kFailed;
  WriteDriftReason(t.s, t.plan, tr.course);
}

// ---- failure reasons, from the navigation estimate -------------------------------------------

bool DockingSupervisor::CheckPresetHold(const SensorData& s, const DockingPlan& plan, bool after_hold) {
  // After a hold that was pushed out, the best estimate decides: the hold has just shown that the
  // point is not held, so the benefit of the doubt given on the braking leg is spent (math.md §6.8).
  PresetHoldPrediction p = PredictPresetHold(s, plan.final_heading, d_, vehicle_, after_hold ? 0.0 : kPredictionSigmas);
  // ... but a refusal needs the current to be there (EstimatedCrossCurrent's `present`) or beyond
  // the limit by kRestRefusalSigmas. Giving the heading up (into_current) needs no more than the
  // best estimate; the free hold that takes over holds in still water as well.
  const bool may_release = d_.final_heading_policy == FinalHeadingPolicy::kIntoCurrent;
  if (after_hold && !may_release && !EstimatedCrossCurrent(s, plan.final_heading).present &&
      std::abs(p.across) - kRestRefusalSigmas * p.sigma <= p.limit)
    p.feasible = true;
  if (after_hold && p.feasible) return true;  // the braking leg's verdict stands
  prediction_ = p;
  const char* when = after_hold ? "at rest at P0" : "on the braking leg";
  if (p.feasible) return true;
  if (d_.final_heading_policy == FinalHeadingPolicy::kAttempt) {
    std::snprintf(note_, sizeof note_,
                  "final_heading_policy attempt: the estimated water current across the final heading %.1f deg was "
                  "%.3f +- %.3f m/s %s, more than the %.3f m/s the vehicle holds at rest at a preset "
                  "heading; the docking went on with the heading",
                  RadToDeg(plan.final_heading), p.across, p.sigma, when, p.limit);
    return true;
  }
  const bool release =
      d_.final_heading_policy == FinalHeadingPolicy::kIntoCurrent && p.change <= d_.final_heading_change_max;
  if (release) {
    d_.constrained = false;  // from here on a free-heading docking, whose hold turns into the current
    std::snprintf(note_, sizeof note_,
                  "final_heading_policy into_current: the estimated water current across the final heading %.1f deg "
                  "was %.3f +- %.3f m/s %s, more than the %.3f m/s the vehicle holds at rest at a "
                  "preset heading, so the final heading was given up for the current's (%.1f deg, %.1f deg from it)",
                  RadToDeg(plan.final_heading), p.across, p.sigma, when, p.limit, RadToDeg(p.into_heading),
                  RadToDeg(p.change));
    return true;
  }
  state_ = MissionState::kFailed;
  const int n = std::snprintf(
      failure_, sizeof failure_,
      "docking refused %s: the estimated water current across the final heading %.1f deg is %.3f "
      "+- %.3f m/s, more than the %.3f m/s the vehicle holds at rest at a preset heading (the only lateral force "
      "at rest, the deflected thrust, also turns the hull); heading into the current would be %.1f deg, %.1f deg "
      "from it",
      when, RadToDeg(plan.final_heading), p.across, p.sigma, p.limit, RadToDeg(p.into_heading), RadToDeg(p.change));
  if (n < 0 || n >= static_cast<int>(sizeof failure_)) return false;
  if (d_.final_heading_policy == FinalHeadingPolicy::kIntoCurrent) {
    std::snprintf(failure_ + n, sizeof failure_ - static_cast<std::size_t>(n),
                  ", beyond final_heading_change_max %.1f deg", RadToDeg(d_.final_heading_change_max));
  } else {
    std::snprintf(failure_ + n, sizeof failure_ - static_cast<std::size_t>(n),
                  " (final_heading_policy: into_current would accept it)");
  }
  return false;
}

void DockingSupervisor::WriteDriftReason(const SensorData& s, const DockingPlan& plan, double course) {
  const DockParams& d = d_;
  const CrossCurrent cc = EstimatedCrossCurrent(s, course);
  int n = std::snprintf(failure_, sizeof failure_,
                        "docking: stopping at P0, the vehicle drifts across the docking axis at %.3f m/s over ground "
                        "(speed_tolerance %.3f m/s) for %.0f s without docking",
                        std::abs(drift_), d.speed_tolerance, stop_time_);
  if (n < 0 || n >= static_cast<int>(sizeof failure_)) return;
  char* rest = failure_ + n;
  const std::size_t room = sizeof failure_ - static_cast<std::size_t>(n);
  if (cc.present && d.constrained) {
    std::snprintf(rest, room,
                  ": the estimated water current across the axis is %.3f m/s; at rest the only lateral force, "
                  "the deflected thrust, also turns the vehicle, so it can hold a point only heading into the "
                  "current, not with the final heading %.1f deg",
                  cc.across, RadToDeg(plan.final_heading));
  } else if (cc.present) {
    std::snprintf(rest, room,
                  ": the estimated water current across the axis is %.3f m/s, more than the vehicle holds while "
                  "it turns into it",
                  cc.across);
  } else {
    std::snprintf(rest, room,
                  ": no water current is estimated across the axis (%.3f +- %.3f m/s), so the drift is the "
                  "vehicle's own sideways motion left from the approach, which it has no lateral force to stop at rest",
                  cc.across, cc.sigma);
  }
}

void DockingSupervisor::WriteStoppedOutsideReason(const SensorData& s, const DockingPlan& plan, double course,
                                                  double position_error) {
  const DockParams& d = d_;
  const CrossCurrent cc = EstimatedCrossCurrent(s, course);
  int n = std::snprintf(failure_, sizeof failure_,
                        "docking: %d approaches stopped at P0 outside the tolerances (position error %.2f m", retries_,
                        position_error);
  if (n < 0 || n >= static_cast<int>(sizeof failure_)) return;
  if (d.constrained) {
    const int m = std::snprintf(failure_ + n, sizeof failure_ - static_cast<std::size_t>(n), ", heading error %.1f deg",
                                RadToDeg(std::abs(WrapPi(s.heading - plan.final_heading))));
    if (m < 0) return;
    n += m;
    if (n >= static_cast<int>(sizeof failure_)) return;
  }
  std::snprintf(failure_ + n, sizeof failure_ - static_cast<std::size_t>(n),
                cc.present ? "; estimated water current across the axis %.3f m/s)"
                           : "; no water current estimated across the axis: %.3f m/s)",
                cc.across);
}

}  // namespace swan
