#pragma once
/// The guidance-and-attitude half of the vehicle controller: SensorData in, set-points out
/// (heading, pitch and speed references, thrust, the deflection demand (δd*, δr*) and the
/// propeller speed). The thrust-vector-control half turns the deflection demand into motor
/// voltages. Planning happens once in Start() (it may allocate); Update() never allocates or throws.
#include <string>
#include <vector>

#include "swan/common/signals.hpp"
#include "swan/control/attitude.hpp"
#include "swan/control/controller.hpp"
#include "swan/control/docking.hpp"
#include "swan/control/docking_supervisor.hpp"
#include "swan/control/guidance.hpp"
#include "swan/control/min_speed.hpp"
#include "swan/control/mission_params.hpp"
#include "swan/control/path.hpp"
#include "swan/control/speed.hpp"
#include "swan/wrist/wrist.hpp"

namespace swan {

/// What the autopilot is doing.
enum class AutopilotPhase {
  kIdle,     ///< open-loop mission or not started: no guidance output
  kTransit,  ///< straight LOS leg (waypoints, first docking leg, staging)
  kContour,  ///< broken-line segments, the circle arc, or following a 3-D path
  kBraking,  ///< the braking leg P1 → P0
  kHolding,  ///< docked: holding P0 and φ0
  kDone,     ///< finished (end of path / last waypoint) or failed: thrust off
};
inline constexpr std::array<EnumName<AutopilotPhase>, 6> kAutopilotPhaseNames{{{AutopilotPhase::kIdle, "idle"},
                                                                               {AutopilotPhase::kTransit, "transit"},
                                                                               {AutopilotPhase::kContour, "contour"},
                                                                               {AutopilotPhase::kBraking, "braking"},
                                                                               {AutopilotPhase::kHolding, "holding"},
                                                                               {AutopilotPhase::kDone, "done"}}};

struct AutopilotOutput {
  double heading_ref{0.0};      ///< φ* [rad]
  double pitch_ref{0.0};        ///< ψ* after the ψ_max clamp [rad]
  double speed_ref{0.0};        ///< v* [m/s]
  double thrust_ref{0.0};       ///< T* [N]
  Deflection deflection_ref{};  ///< (δd*, δr*) [rad]
  double prop_speed_ref{0.0};   ///< n* [rev/s]
  int leg{0};                   ///< docking leg / waypoint / path segment (user's numbering)
  int dock_retries{0};          ///< back-off-and-retry attempts on the braking leg so far
  double cross_track{0.0};      ///< signed horizontal (docking) or 3-D (path) cross-track error [m]
  double course_ref{0.0};       ///< χ*, course over ground the guidance law asks for [rad]
  double flight_path_ref{0.0};  ///< γ*, flight-path angle the guidance law asks for [rad]
  double sideslip{0.0};         ///< filtered β = φ − χ added to χ* to make φ* [rad]
  double angle_of_attack{0.0};  ///< filtered α = ψ − γ added to γ* to make ψ* [rad]
  MissionState state{MissionState::kRunning};
  AutopilotPhase phase{AutopilotPhase::kIdle};
  bool pitch_limited{false};  ///< ψ* was clamped to ψ_max(v)
  bool target_behind{false};  ///< |e_φ| > 90°: manoeuvring thrust and saturated δr*
};

/// Result of planning a mission at its start point: a status and one human sentence the caller
/// can turn into a ConfigError.
struct PlanReport {
  PlanStatus status{PlanStatus::kNotPlanned};
  std::string message;
  std::string key{};  ///< the scenario key the report is about ("mission.path.points"), "" if none
};

class Autopilot {
 public:
  Autopilot(const AttitudeParams& attitude, const SpeedParams& speed, const GuidanceParams& guidance,
            const MissionParams& mission, const VehicleModelParams& vehicle);

  /// Plans the mission from the first sensor sample and resets all loop states. A failed plan
  /// leaves the autopilot in MissionState::kFailed (thrust off).
  PlanReport Start(const SensorData& s);
  /// One step of the vehicle loops [dt in s]. Allocation-free.
  AutopilotOutput Update(const SensorData& s, double dt);

  const PlanReport& plan_report() const { return report_; }
  const DockingPlan& docking_plan() const { return dock_; }
  const Path3& path() const { return path_; }
  MissionState mission_state() const { return state_; }
  const MissionParams& mission() const { return mission_; }
  int dock_retries() const { return dock_supervisor_.retries(); }
  /// Why the mission failed, one sentence ("" while it has not failed or for a failed plan, whose
  /// reason is plan_report().message). Filled without allocation.
  const char* failure_reason() const { return dock_supervisor_.failure_reason(); }
  /// Filtered velocity over ground across the docking axis while stopping at P0 [m/s]
  /// (positive to the left of the axis; docs/guidance.md §5, "Current").
  double dock_drift() const { return dock_supervisor_.drift(); }
  /// The docking supervisor: the preset-hold prediction, the final heading released, its note.
  const DockingSupervisor& dock_supervisor() const { return dock_supervisor_; }
  /// Largest |ψ*| holdable at speed v with the guidance margin [rad] (math.md §7).
  double PitchLimit(double speed) const;
  /// Surge speed needed for a steady climb or dive at flight-path angle γ with the guidance
  /// margin on δd [m/s] (docs/guidance.md §6).
  double ClimbSpeed(double flight_path_angle) const;
  /// Horizontal length over which a first leg of this length changes height [m].
  double ClimbLength(double leg_length) const;
  /// Pitch set-point of the level legs for a height error y_d − y [m] and the body heave speed
  /// v_b,y [m/s]: ψ* = −k_e·(y_d − y) + k_v·v_b,y, limited (docs/guidance.md §4.1, §11) [rad].
  double LevelPitch(double height_error, double heave_speed = 0.0) const;
  /// Pitch set-point of a straight leg of slope γ flown at speed V on the low (α ≈ 0) branch of
  /// steady flight (docs/guidance.md §4.2): ψ* = γ + α_low(γ, V) + LevelPitch about the model's
  /// steady heave; `low` is false (and the return value γ) when the slope needs more than
  /// low_branch_alpha_max there, so the leg flies the nose-up branch [rad].
  double StraightLegPitch(double slope, double height_error, double heave_speed, double speed, bool& low) const;
  /// Smallest turn radius the guidance plans corners with at surge speed v: MinTurnRadius with
  /// min_speed_margin·δd,max and controller.speed.thrust_max [m].
  double TurnRadius(double speed) const;
  /// The path the guidance steers on: the mission's path with its corner arcs (math.md §6.5).
  const Path3& guide_path() const { return guide_; }
  /// Speed set-point of the first docking leg: the cruise speed, raised when the climb needs it [m/s].
  double transit_speed() const { return transit_speed_; }

 private:
  // Planning (autopilot_plan.cpp): one step per mission type; v_top is the top speed at thrust_max.
  PlanReport Plan(const Vec3& start);
  PlanReport PlanDock(const Vec3& start, double v_top);
  PlanReport PlanWaypoints(const Vec3& start, double v_top) const;
  PlanReport PlanPath(double v_top);
  PlanReport PlanCorners(const PathParams& pp);
  PlanReport CornerTooSharp(const PathParams& pp, const PathCorner& c, double v_corner, double r_turn) const;
  PlanReport CheckPathSpeeds(const PathParams& pp, const std::string& shape_key) const;
  PlanReport CheckPitch(const Vec3& from, const Vec3& to, double speed, const char* what) const;
  PlanReport TooFast(double v, const char* key, double v_top) const;
  void UpdateDock(const SensorData& s, double dt, AutopilotOutput& out);
  void UpdateWaypoints(const SensorData& s, AutopilotOutput& out);
  void UpdatePath(const SensorData& s, AutopilotOutput& out);
  void UpdateSlip(const SensorData& s, double dt, bool climbing);
  /// The reference models between the set-points and the blocks (AttitudeParams::reference):
  /// replace the errors and the rates' set-points by the shaped ones; a model follows the
  /// measured attitude while its block is bypassed (heading: target-behind turn; both: holding).
  void ShapeSetPoints(const SensorData& s, bool bypass_heading, bool bypass_both, double dt, AttitudeRates& rates,
                      double& e_heading, double& e_pitch);

  AttitudeParams attitude_p_;
  SpeedParams speed_p_;
  GuidanceParams guidance_p_;
  MissionParams mission_;
  VehicleModelParams vehicle_;
  AttitudeController attitude_;
  SpeedController speed_;
  TurnHysteresis hysteresis_;
  ReferenceModel heading_shaper_;
  ReferenceModel pitch_shaper_;
  DockingSupervisor dock_supervisor_;
  HoldForce hold_{};  ///< the supervisor's direct thrust-vector request while holding

  PlanReport report_{};
  DockingPlan dock_{};
  Path3 path_{};
  Path3 guide_{};                     ///< path_ with its corners replaced by arcs (steering only)
  double guide_s_{0.0};               ///< arc length on guide_ [m]
  std::vector<Vec2> corner_zones_{};  ///< [from, to] arc lengths on guide_ flown with corner_lookahead [m]
  MissionState state_{MissionState::kRunning};
  AutopilotPhase phase_{AutopilotPhase::kIdle};
  int leg_{0};
  double path_s_{0.0};
  double start_y_{0.0};          ///< height of the start point [m]
  double start_heading_{0.0};    ///< heading at the start (the height-change spiral is tangent to it) [rad]
  double transit_speed_{0.0};    ///< speed set-point of the first docking leg [m/s]
  double sideslip_{0.0};         ///< filtered β [rad]
  double angle_of_attack_{0.0};  ///< filtered α [rad]
  bool climbing_{true};          ///< the current leg changes height (α compensation on)
  bool started_{false};
};

/// Plans a mission from `start` without running it (for validation before a run).
PlanReport CheckMission(const AttitudeParams& attitude, const SpeedParams& speed, const GuidanceParams& guidance,
                        const MissionParams& mission, const VehicleModelParams& vehicle, const Vec3& start);

}  // namespace swan
