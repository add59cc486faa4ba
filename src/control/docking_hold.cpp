// The docking supervisor at P0: arrival, station keeping and, for a free final heading, homing
// (math.md §6.6, §6.7; docs/guidance.md §12). The legs before it are in docking_supervisor.cpp.
#include <algorithm>
#include <cmath>

#include "swan/common/rotation.hpp"
#include "swan/control/attitude.hpp"
#include "swan/control/autopilot.hpp"
#include "swan/control/docking_supervisor.hpp"
#include "swan/control/hold_aim.hpp"

namespace swan {

namespace {

// Station keeping (math.md §6.6).
constexpr double kHoldHeadingBandwidthRatio = 1.5;  // heading loop bandwidth / position loop bandwidth
constexpr double kHoldTiltShare = 0.8;              // share of delta_d_max the hold may tilt the axis
constexpr double kHoldGraceTime = 2.0;              // [s] outside the tolerances this long: re-approach
constexpr double kHoldFlipForce = 0.3;              // [N] pull against the latched thrust sign that turns it over
constexpr double kPaceDeadForce = 0.005;            // [N] sideways force below which the hold does not pace
constexpr double kPaceMin = 0.1;                    // [N] smallest pacing thrust
constexpr double kPaceAlign = 0.01;                 // [rad] heading within this of the stroke's offset: push
constexpr double kPaceAlignRate = 0.005;            // [rad/s] ... and turning slower than this
constexpr double kPaceBand = 0.05;                  // [m] hysteresis of the pacing relay on the axial error
constexpr double kPaceTurnTime = 1.5;       // [s] the switching curve allows this long for the turn to the next offset
constexpr double kHoldPropSignSpeed = 0.3;  // [rev/s] below this the propeller's sign is taken as the latched one
// In a current the hold thrusts steadily against it, so the axial push that the tilt limit adds to
// every vertical force (HoldThrust) keeps one sign and moves the vehicle upstream; the vertical loop
// is then run this much slower, which takes its share of the filter's heave-velocity noise down
// with it, from an estimated current of kHoldVerticalSlowCurrent (docs/guidance.md §12.9).
constexpr double kHoldVerticalCurrentShare = 0.5;
constexpr double kHoldVerticalSlowCurrent = 0.01;  // [m/s]
// Free final heading: the hull is turned along the horizontal force wanted (math.md §6.7).
constexpr double kVectorBandwidthShare = 0.4;  // horizontal position loop, times hold_bandwidth: slower than the turn
constexpr double kVectorDeadForce =
    0.08;  // [N] below this aiming force (0.15 m of error in still water) the heading stays
constexpr double kVectorTurnPush = 0.3;  // [N] axial push the turn may add beyond the one wanted
constexpr double kVectorEndHysteresis =
    0.35;  // [rad] past 90° by this much the other end of the hull is turned to the force
constexpr double kHomingTimeout = 90.0;     // [s] homing without arriving this long: back off and re-approach
constexpr double kAlignTimeout = 60.0;      // [s] aligning to φ0 at rest without arriving this long: re-approach
constexpr double kDragAimCurrent = 0.03;    // [m/s] estimated current from which the aim uses the hull's drag model
constexpr double kDragAimSoftening = 0.04;  // [m/s] flow across the hull below which that aim's law is linear
constexpr double kAimRateFilterTime = 1.0;  // [s] low-pass on the aim's turn rate fed to the heading loop while homing
// [m] largest horizontal (and vertical) error the free hold's PD acts on: homing from farther off
// closes at about kVectorBandwidthShare·hold_bandwidth·2.5/2 = 0.1 m/s with a force of a few
// newtons instead of one that grows with the distance (docs/guidance.md §12.9).
constexpr double kHomingErrorMax = 2.5;

}  // namespace

bool DockingSupervisor::InsideHoldTolerance(const SensorData& s) const {
  if ((s.p_0G - d_.target).norm() > d_.position_tolerance) return false;
  if (s.v_b.norm() > d_.speed_tolerance) return false;
  if (d_.constrained && std::abs(WrapPi(s.heading - hold_heading_)) > d_.heading_tolerance) return false;
  return true;
}

// The thrust vector from the force wanted in the roll-free frame {f}: the axis is kept inside the
// tilt the hold may use (a forward, or reverse, component of at least |F_yz|/tan δ in the latched
// direction; a pull against it below the flip force is dropped), and chosen for the sign the
// propeller has now, so that while it reverses the vertical and lateral components still push the
// right way: T_now·axis ∥ (·, fy, fz).
HoldForce DockingSupervisor::HoldThrust(const SensorData& s, double fx, double fy, double fz) const {
  const double fx_min = std::hypot(fy, fz) / std::tan(kHoldTiltShare * vehicle_.delta_d_max);
  const double along = std::max(hold_sign_ * fx, fx_min);  // ≥ 0, in the latched direction
  HoldForce h;
  h.active = true;
  const Vec3 force(hold_sign_ * along, fy, fz);
  const double norm = force.norm();
  h.thrust = hold_sign_ * norm;
  const double sign_now = std::abs(s.prop_speed) > kHoldPropSignSpeed ? (s.prop_speed > 0.0 ? 1.0 : -1.0) : hold_sign_;
  h.axis = norm > 0.0 ? Vec3(Vec3(along, sign_now * fy, sign_now * fz) / norm) : Vec3(Vec3::UnitX());
  return h;
}

double DockingSupervisor::VerticalHoldForce(const SensorData& s, const Vec3& e, const Vec3& v, const Vec3& w) const {
  const double om =
      (s.current_0.norm() >= kHoldVerticalSlowCurrent ? kHoldVerticalCurrentShare : 1.0) * d_.hold_bandwidth;
  return vehicle_.lateral_mass * (om * om * e.y() - 2.0 * om * v.y()) + vehicle_.d2y * w.y() * std::abs(w.y());
}

bool DockingSupervisor::Retry(const SensorData& s, const DockingPlan& plan, double course) {
  if (++retries_ <= kMaxDockRetries) return true;
  state_ = MissionState::kFailed;
  WriteStoppedOutsideReason(s, plan, course, (s.p_0G - d_.target).norm());
  return false;
}

void DockingSupervisor::LatchThrustSign(double fx) {
  // The latched sign turns over only on a clear pull the other way: the propeller takes seconds to
  // reverse at these speeds.
  if (fx * hold_sign_ < -kHoldFlipForce) hold_sign_ = -hold_sign_;
}

// Station keeping at P0 with a preset heading (math.md §6.6). At rest the speed and attitude loops
// have no authority, so the thrust vector is asked for directly, in the roll-free frame {f}:
//  * vertical: a critically damped PD on the height error, plus the drag of the relative flow;
//  * heading: a PD whose lateral thrust component turns the hull about G (M_y = |PG|·F_z);
//  * along the axis: a PD, plus the drag of the relative flow;
//  * sideways: nothing acts across the hull but the thrust, and at rest a lateral thrust
//    component only trades sideways momentum for yaw (m'·Δv_z = (I'/|PG|)·Δr), so the sideways
//    error is corrected by turning the hull by a small offset Δφ (within the heading budget) and
//    pushing along it, T·sin Δφ = −f_z. While a sideways force is wanted the axial channel
//    paces: a relay with hysteresis on the axial error left after braking alternates the
//    thrust between ±F_p, F_p = |f_z|/sin(budget) within [kPaceMin, kPaceMax], and the offset
//    follows the propeller's present sign, so both halves push the same way sideways.
HoldForce DockingSupervisor::StationKeeping(const SensorData& s, double budget) {
  const Mat3 r_free = RotationFromEuler({s.heading, s.pitch, 0.0});
  const Vec3 e = r_free.transpose() * (d_.target - s.p_0G);
  const Vec3 v = r_free.transpose() * GroundVelocityWorld(s);
  const Vec3 w = v - r_free.transpose() * s.current_0;  // velocity through the water
  const double om = d_.hold_bandwidth;
  const double drag_x = vehicle_.d2x * w.x() * std::abs(w.x());
  const double fy = VerticalHoldForce(s, e, v, w);
  const double f_side =
      vehicle_.lateral_mass * (om * om * e.z() - 2.0 * om * v.z()) + vehicle_.d2y * w.z() * std::abs(w.z());

  // Axial channel: the PD, or pacing while a sideways force is wanted. Pacing turns the hull to
  // the offset of the coming stroke first and pushes only once it is there, so that the stroke's
  // thrust pushes sideways the right way from its start.
  const double heading_rate = HeadingPitchRates(s.w_b, s.pitch, s.roll).heading_rate;
  double fx = vehicle_.surge_mass * (om * om * e.x() - 2.0 * om * v.x()) + drag_x;
  const bool pacing = std::abs(f_side) > kPaceDeadForce;
  hold_offset_ = 0.0;
  if (pacing) {
    const double pace = std::clamp(std::abs(f_side) / std::sin(budget), kPaceMin, kPaceMax);
    // Bang-bang with the time-optimal switching curve: the axial error left once the present
    // axial speed is braked at the pacing acceleration, with a hysteresis band.
    const double accel = pace / vehicle_.surge_mass;
    const double predicted = e.x() - v.x() * kPaceTurnTime - v.x() * std::abs(v.x()) / (2.0 * accel);
    if (predicted * hold_sign_ < -kPaceBand) hold_sign_ = -hold_sign_;
    // A hull turned by Δφ (counter-clockwise) pushes a thrust T to port: f_z = −T sin Δφ.
    hold_offset_ = -std::asin(std::clamp(f_side / (hold_sign_ * pace), -std::sin(budget), std::sin(budget)));
    const bool aligned = std::abs(WrapPi(hold_heading_ + hold_offset_ - s.heading)) < kPaceAlign &&
                         std::abs(heading_rate) < kPaceAlignRate;
    fx = (aligned ? hold_sign_ * pace : 0.0) + drag_x;
  } else {
    LatchThrustSign(fx);
  }

  const double om_h = kHoldHeadingBandwidthRatio * om;
  const double e_h = WrapPi(hold_heading_ + hold_offset_ - s.heading);
  const double fz = vehicle_.yaw_inertia * (om_h * om_h * e_h - 2.0 * om_h * heading_rate) / vehicle_.thrust_arm;
  return HoldThrust(s, fx, fy, fz);
}

// Station keeping with a free final heading (math.md §6.7): the horizontal force wanted is a PD on
// the position over ground plus the drag of the flow through the water, in world axes; the hull is
// turned along it (the heading set-point follows its direction whenever it exceeds a dead band),
// and the thrust pushes with its component along the hull. In a current the drag term dominates,
// so the vehicle ends heading into the current (weathervaning); a sideways error tilts the wanted
// force and with it the heading, so that the thrust gets the sideways component at rest that a
// fixed heading cannot have. While homing (`homing`), the aim turns steadily as the vehicle closes
// on P0 from the side, and its turn rate is fed forward to the heading loop, which otherwise lags
// a turning aim and pushes along the lagging hull round P0 (docs/guidance.md §12.6); at P0 the aim
// swings as the vehicle passes it, and the hold does without.
HoldForce DockingSupervisor::VectoredKeeping(const SensorData& s, double dt, bool homing) {
  const double om = d_.hold_bandwidth;
  Vec3 e0 = d_.target - s.p_0G;
  const double e_horizontal = std::hypot(e0.x(), e0.z());
  if (e_horizontal > kHomingErrorMax) {
    e0.x() *= kHomingErrorMax / e_horizontal;
    e0.z() *= kHomingErrorMax / e_horizontal;
  }
  e0.y() = std::clamp(e0.y(), -kHomingErrorMax, kHomingErrorMax);
  const Vec3 v_g = GroundVelocityWorld(s);
  const Vec3 w0 = v_g - s.current_0;
  const Vec3 w_h(w0.x(), 0.0, w0.z());
  // The PD acts on the centre of percussion C, which a turn at rest does not move (math.md §6.7):
  // its error is the one G will have once the hull has turned to the held heading, and its
  // velocity leaves out the sway that the turn itself gives G.
  const double pivot = vehicle_.yaw_inertia / (vehicle_.lateral_mass * vehicle_.thrust_arm);
  const double heading_rate = HeadingPitchRates(s.w_b, s.pitch, s.roll).heading_rate;
  const Vec3 e_c =
      Vec3(e0.x(), 0.0, e0.z()) + pivot * FromPlane(HeadingDir(hold_heading_) - HeadingDir(s.heading), 0.0);
  const Vec3 v_c = Vec3(v_g.x(), 0.0, v_g.z()) + pivot * heading_rate * FromPlane(LeftNormal(s.heading), 0.0);
  const double om_p = kVectorBandwidthShare * om;
  // The hull is aimed by the position error and the flow alone; the damping acts through the
  // thrust along the hull only, so that the heading does not chase the velocity's small swings.
  const Vec3 f_aim = vehicle_.surge_mass * om_p * om_p * e_c + vehicle_.d2x * w_h.norm() * w_h;
  const Vec3 f_h = f_aim - 2.0 * om_p * vehicle_.surge_mass * v_c;
  if (f_aim.norm() > kVectorDeadForce) {
    // Turn the nearer end of the hull to the force, the nose or the tail with reverse thrust, so
    // that no turn is longer than about 90°.
    double direction = std::atan2(-f_aim.z(), f_aim.x());
    if (s.current_0.norm() >= kDragAimCurrent) {
      // In a current, the heading at which thrust and the hull's drag model give the PD force,
      // its damping included (math.md §6.7).
      const Vec3 f_pd = vehicle_.surge_mass * om_p * (om_p * e_c - 2.0 * v_c);
      direction = HullDragAim(f_pd, w_h, vehicle_.d2x, vehicle_.d2y, kDragAimSoftening, direction);
    }
    const double off = std::abs(WrapPi(direction - s.heading));
    if (!vector_reverse_ && off > 0.5 * kPi + kVectorEndHysteresis) vector_reverse_ = true;
    if (vector_reverse_ && off < 0.5 * kPi - kVectorEndHysteresis) vector_reverse_ = false;
    hold_heading_ = vector_reverse_ ? WrapPi(direction + kPi) : direction;
    if (aim_valid_ && dt > 0.0)
      aim_rate_ += (1.0 - std::exp(-dt / kAimRateFilterTime)) * (WrapPi(direction - aim_prev_) / dt - aim_rate_);
    aim_prev_ = direction;
    aim_valid_ = true;
  } else {
    aim_valid_ = false;  // no aim: the heading stays, and the rate is not fed
  }
  hold_offset_ = 0.0;

  const Mat3 r_free = RotationFromEuler({s.heading, s.pitch, 0.0});
  const Vec3 e = r_free.transpose() * e0;
  const Vec3 v = r_free.transpose() * v_g;
  const double fy = VerticalHoldForce(s, e, v, r_free.transpose() * w0);
  const double fx = (r_free.transpose() * f_h).x();
  LatchThrustSign(fx);
  // The heading: a rate loop on a rate set-point that can still be braked at half the turn's
  // largest angular acceleration, so that a saturated turn keeps its damping and does not overshoot. The
  // lateral component that turns the hull needs an axial one (the tilt limit of HoldThrust); the
  // turn may add at most kVectorTurnPush of axial push to the one the PD wants.
  const double om_h = kHoldHeadingBandwidthRatio * om;
  const double e_h = WrapPi(hold_heading_ - s.heading);
  const double turn_max = std::tan(kHoldTiltShare * vehicle_.delta_d_max) * (std::abs(fx) + kVectorTurnPush);
  const double accel_max = vehicle_.thrust_arm * turn_max / vehicle_.yaw_inertia;
  const double rate_ref =
      std::copysign(std::min(0.5 * om_h * std::abs(e_h), std::sqrt(accel_max * std::abs(e_h))), e_h) +
      (homing && aim_valid_ ? aim_rate_ : 0.0);
  const double fz =
      std::clamp(vehicle_.yaw_inertia * om_h * (rate_ref - heading_rate) / vehicle_.thrust_arm, -turn_max, turn_max);
  return HoldThrust(s, fx, fy, fz);
}

void DockingSupervisor::Arrive(const SensorData& s, const DockingPlan& plan, double course, AutopilotOutput& out,
                               DockingTick& tick) {
  holding_ = true;
  homing_ = false;
  hold_time_ = 0.0;
  outside_time_ = 0.0;
  hold_heading_ = d_.constrained ? plan.final_heading : s.heading;
  drift_ = 0.0;
  stop_time_ = 0.0;
  if (d_.hold <= 0.0) state_ = MissionState::kComplete;
  tick.reset_speed_integral = true;  // drop the braking integral so it does not push the vehicle off P0
  Hold(s, plan, 0.0, course, out, tick);
}

void DockingSupervisor::Hold(const SensorData& s, const DockingPlan& plan, double dt, double course,
                             AutopilotOutput& out, DockingTick& tick) {
  tick.hold =
      d_.constrained ? StationKeeping(s, kHoldOffsetShare * d_.heading_tolerance) : VectoredKeeping(s, dt, false);
  tick.climbing = false;
  out.phase = AutopilotPhase::kHolding;
  out.heading_ref = WrapPi(hold_heading_ + hold_offset_);
  out.pitch_ref = 0.0;
  out.speed_ref = 0.0;
  hold_time_ += dt;
  outside_time_ = InsideHoldTolerance(s) ? 0.0 : outside_time_ + dt;
  if (state_ == MissionState::kRunning && hold_time_ >= d_.hold) state_ = MissionState::kComplete;
  if (state_ == MissionState::kRunning && outside_time_ >= kHoldGraceTime) {
    // Pushed out of the tolerances while holding: with a preset heading back off along the axis
    // (to reapproach_length behind P0) and approach again; with a free one home onto P0 from where
    // the vehicle is.
    holding_ = false;
    // A preset heading pushed out: the current estimated at rest may show now that φ0 cannot be
    // held; the policy then refuses the docking or gives the heading up (math.md §6.8).
    if (d_.constrained && !CheckPresetHold(s, plan, true)) return;
    if (Retry(s, plan, course)) {
      backing_off_ = d_.constrained;
      homing_ = !d_.constrained;
      homing_time_ = 0.0;
    }
  }
}

void DockingSupervisor::Align(const SensorData& s, const DockingPlan& plan, double dt, double course,
                              AutopilotOutput& out, DockingTick& tick) {
  if (Docked(s, plan)) {
    aligning_ = false;
    Arrive(s, plan, course, out, tick);
    return;
  }
  hold_heading_ = plan.final_heading;
  tick.hold = StationKeeping(s, kHoldOffsetShare * d_.heading_tolerance);
  tick.climbing = false;
  out.phase = AutopilotPhase::kBraking;  // not yet docked: the hold window has not begun
  out.heading_ref = WrapPi(hold_heading_ + hold_offset_);
  out.pitch_ref = 0.0;
  out.speed_ref = 0.0;
  align_time_ += dt;
  const bool inside = (s.p_0G - d_.target).norm() <= d_.position_tolerance && s.v_b.norm() <= d_.speed_tolerance;
  outside_time_ = inside ? 0.0 : outside_time_ + dt;
  if (outside_time_ < kHoldGraceTime && align_time_ < kAlignTimeout) return;
  // Pushed out of the tolerances, or not at φ0 in time: as a stop outside them.
  aligning_ = false;
  BackOffAtRest(s, plan, course);
}

void DockingSupervisor::Home(const SensorData& s, const DockingPlan& plan, double dt, double course,
                             AutopilotOutput& out, DockingTick& tick) {
  if (Docked(s, plan)) {
    Arrive(s, plan, course, out, tick);
    return;
  }
  tick.hold = VectoredKeeping(s, dt, true);
  tick.climbing = false;
  out.phase = AutopilotPhase::kBraking;
  out.heading_ref = hold_heading_;
  out.pitch_ref = 0.0;
  out.speed_ref = 0.0;
  homing_time_ += dt;
  if (homing_time_ < kHomingTimeout) return;
  homing_ = false;
  backing_off_ = Retry(s, plan, course);
}

}  // namespace swan
