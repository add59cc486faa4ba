#pragma once
/// The docking state machine (docs/guidance.md §5, §12; math.md §6.4, §6.6): it flies the legs of
/// a DockingPlan, brakes onto P0, holds station there for `mission.dock.hold` seconds, and backs
/// off to re-approach when the vehicle stops, or is pushed, outside the tolerances. It writes the
/// guidance part of an AutopilotOutput (course, flight-path angle, speed set-point, phase, leg);
/// while holding it also asks for a thrust vector directly (HoldForce), because at rest the speed
/// and attitude loops have no authority. Allocation-free; Start() resets everything.
#include "swan/common/rotation.hpp"
#include "swan/control/controller.hpp"
#include "swan/control/docking.hpp"
#include "swan/control/docking_feasibility.hpp"
#include "swan/control/guidance.hpp"
#include "swan/control/min_speed.hpp"
#include "swan/control/mission_params.hpp"

namespace swan {

class Autopilot;

/// Measured velocity over ground in world axes.
inline Vec3 GroundVelocityWorld(const SensorData& s) { return RotationFromEuler({s.heading, s.pitch, s.roll}) * s.v_b; }

struct AutopilotOutput;

/// A thrust command asked for directly while holding station: the signed thrust T and the unit
/// thrust axis in the roll-free frame (x along the hull's heading-and-pitch axis, y up, z
/// starboard). The force the supervisor wants is T·axis once the propeller has the sign of T.
struct HoldForce {
  bool active{false};
  double thrust{0.0};        ///< T* [N]
  Vec3 axis{Vec3::UnitX()};  ///< unit thrust axis, inside the tilt the hold may use
};

/// What one tick of the supervisor tells the autopilot besides the set-points.
struct DockingTick {
  bool climbing{false};  ///< the leg changes height: angle-of-attack compensation on
  bool reset_speed_integral{false};
  HoldForce hold{};
};

class DockingSupervisor {
 public:
  DockingSupervisor(const DockParams& dock, const GuidanceParams& guidance, const VehicleModelParams& vehicle);

  void Start(double start_y, double transit_speed);
  /// One vehicle tick on `plan`; `ap` gives the vertical laws (LevelPitch, ClimbLength).
  DockingTick Update(const SensorData& s, double dt, const DockingPlan& plan, const Autopilot& ap,
                     AutopilotOutput& out);

  MissionState state() const { return state_; }
  int leg() const { return leg_; }
  int retries() const { return retries_; }
  /// Filtered velocity over ground across the docking axis while stopping [m/s].
  double drift() const { return drift_; }
  const char* failure_reason() const { return failure_; }
  /// Preset heading: the verdict on holding φ0 in the estimated current, made on the braking
  /// leg at the target's height (math.md §6.8); not evaluated before, nor for a free final heading.
  const PresetHoldPrediction& prediction() const { return prediction_; }
  /// `final_heading_policy: into_current` applied: the docking goes on with a free final heading.
  bool heading_released() const { return preset_ && !d_.constrained; }
  /// One sentence on a change made to the mission (the final heading given up), "" if none.
  const char* note() const { return note_; }

 private:
  /// What the tracking of the current leg needs of one tick.
  struct LegTick {
    const SensorData& s;
    const DockingPlan& plan;
    const Autopilot& ap;
    const Leg& leg;
    Vec2 q;              // position in the docking plane
    double y_d;          // the target's height [m]
    double depth_pitch;  // pitch set-point of the level legs [rad]
    double dt;
  };
  // One step per leg kind; those that can end their leg return whether it is done.
  bool FlyTransit(const LegTick& t, AutopilotOutput& out, DockingTick& tick) const;
  bool FlyLine(const LegTick& t, AutopilotOutput& out, DockingTick& tick) const;
  bool FlyArc(const LegTick& t, AutopilotOutput& out);
  bool FlySpiral(const LegTick& t, AutopilotOutput& out, DockingTick& tick);
  void FlyBraking(const LegTick& t, AutopilotOutput& out, DockingTick& tick);
  /// Braking onto P0 (neither holding nor backing off): arrival, retry or failure.
  void Stop(const LegTick& t, const SegmentTrack& tr, double lookahead, AutopilotOutput& out, DockingTick& tick);
  /// Stopped at P0 without arriving: aligning at rest, or a re-approach (or the policy's verdict).
  void Stopped(const LegTick& t, const SegmentTrack& tr, AutopilotOutput& out, DockingTick& tick);
  /// Preset heading, at rest at P0 without docking: the policy's verdict on the current estimated
  /// there (refusal or release), else a back-off and a new approach (a retry).
  void BackOffAtRest(const SensorData& s, const DockingPlan& plan, double course);
  /// Drifting across the axis while stopping; `own_sway`: no current is estimated across it.
  void Drifted(const LegTick& t, const SegmentTrack& tr, bool own_sway);
  bool Docked(const SensorData& s, const DockingPlan& plan) const;
  bool InsideHoldTolerance(const SensorData& s) const;
  HoldForce StationKeeping(const SensorData& s, double budget);
  /// The free-heading hold (math.md §6.7); `homing`: the aim's turn rate is fed to the heading loop.
  HoldForce VectoredKeeping(const SensorData& s, double dt, bool homing);
  HoldForce HoldThrust(const SensorData& s, double fx, double fy, double fz) const;
  void LatchThrustSign(double fx);
  /// The vertical channel of both holds: a PD on the height error plus the drag of the flow, in {f};
  /// its bandwidth is halved while a current is estimated (math.md §6.6).
  double VerticalHoldForce(const SensorData& s, const Vec3& e, const Vec3& v, const Vec3& w) const;
  /// Counts one more retry; past kMaxDockRetries the mission fails with the stopped-outside reason
  /// and false is returned.
  bool Retry(const SensorData& s, const DockingPlan& plan, double course);
  void Arrive(const SensorData& s, const DockingPlan& plan, double course, AutopilotOutput& out, DockingTick& tick);
  /// Free final heading, near P0 but not yet arrived: the vectored station keeping brings the
  /// vehicle onto P0 from where it is (math.md §6.7).
  void Home(const SensorData& s, const DockingPlan& plan, double dt, double course, AutopilotOutput& out,
            DockingTick& tick);
  /// Preset heading, stopped at P0 within the position tolerance but outside the arrival heading:
  /// the preset station keeping turns the hull to φ0 at rest; the hold begins once it is there.
  void Align(const SensorData& s, const DockingPlan& plan, double dt, double course, AutopilotOutput& out,
             DockingTick& tick);
  void Hold(const SensorData& s, const DockingPlan& plan, double dt, double course, AutopilotOutput& out,
            DockingTick& tick);
  /// Preset heading, on the braking leg (and again `after_hold` was pushed out, on the best
  /// estimate): predicts whether φ0 can be held in the estimated current and applies
  /// final_heading_policy; false when the docking is refused.
  bool CheckPresetHold(const SensorData& s, const DockingPlan& plan, bool after_hold);
  void WriteDriftReason(const SensorData& s, const DockingPlan& plan, double course);
  void WriteStoppedOutsideReason(const SensorData& s, const DockingPlan& plan, double course, double position_error);

  static constexpr int kMaxDockRetries = 3;  ///< re-approaches before the docking is declared failed

  DockParams d_;       ///< d_.constrained is cleared when into_current gives the final heading up
  bool preset_{true};  ///< the mission's own `constrained`
  GuidanceParams g_;
  VehicleModelParams vehicle_;

  MissionState state_{MissionState::kRunning};
  int leg_{0};
  double arc_progress_{0.0};
  double arc_angle_prev_{0.0};
  double start_y_{0.0};
  double transit_speed_{0.0};
  int retries_{0};
  bool backing_off_{false};
  double drift_{0.0};
  double stop_time_{0.0};
  bool holding_{false};         ///< arrived: station keeping at P0
  bool homing_{false};          ///< free final heading: closing on P0 with the vectored hold
  bool aligning_{false};        ///< preset heading, stopped at P0: turning to φ0 at rest before the hold
  double align_time_{0.0};      ///< time spent aligning [s]
  double homing_time_{0.0};     ///< time spent homing [s]
  bool vector_reverse_{false};  ///< free final heading: the tail is turned to the wanted force
  bool aim_valid_{false};       ///< the vectored hold had an aim on the previous tick
  double aim_prev_{0.0};        ///< direction of that aim [rad]
  double aim_rate_{0.0};        ///< low-passed turn rate of the aim [rad/s]
  double hold_time_{0.0};       ///< time held since the last arrival [s]
  double outside_time_{0.0};    ///< time spent outside the tolerances while holding [s]
  double hold_heading_{0.0};    ///< heading held at P0 [rad]
  double hold_sign_{1.0};       ///< latched sign of the station-keeping thrust
  double hold_offset_{0.0};     ///< heading offset steering sideways while holding [rad]
  PresetHoldPrediction prediction_{};
  bool spiral_level_{false};  ///< the spiral has reached the target's height
  char failure_[640]{};
  char note_[320]{};
};

}  // namespace swan
