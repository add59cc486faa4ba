#pragma once
/// What the vehicle is asked to do (YAML block `mission`). Positions are in world {0}
/// (X0, Z0 horizontal, Y0 up; math.md §1.1); headings are φ measured counter-clockwise from X0
/// towards −Z0 (seen from above).
#include <array>
#include <span>
#include <vector>

#include "swan/common/angles.hpp"
#include "swan/common/params.hpp"
#include "swan/common/ranges.hpp"
#include "swan/common/types.hpp"

namespace swan {

enum class MissionType { kOpenLoop, kWaypoints, kDock, kPath };
inline constexpr std::array<EnumName<MissionType>, 4> kMissionTypeNames{{{MissionType::kOpenLoop, "open_loop"},
                                                                         {MissionType::kWaypoints, "waypoints"},
                                                                         {MissionType::kDock, "dock"},
                                                                         {MissionType::kPath, "path"}}};

enum class DockMethod { kBrokenLine, kCircle };
inline constexpr std::array<EnumName<DockMethod>, 2> kDockMethodNames{
    {{DockMethod::kBrokenLine, "broken_line"}, {DockMethod::kCircle, "circle"}}};

/// Direction of the final turn onto the docking axis, in forward time seen from above.
enum class TurnRequest { kAuto, kLeft, kRight };
inline constexpr std::array<EnumName<TurnRequest>, 3> kTurnRequestNames{
    {{TurnRequest::kAuto, "auto"}, {TurnRequest::kLeft, "left"}, {TurnRequest::kRight, "right"}}};

/// What a preset-heading docking does when the estimated current makes the final heading
/// impossible to hold at P0 (math.md §6.8).
enum class FinalHeadingPolicy { kExact, kIntoCurrent, kAttempt };
inline constexpr std::array<EnumName<FinalHeadingPolicy>, 3> kFinalHeadingPolicyNames{
    {{FinalHeadingPolicy::kExact, "exact"},
     {FinalHeadingPolicy::kIntoCurrent, "into_current"},
     {FinalHeadingPolicy::kAttempt, "attempt"}}};

/// Docking at a target with (optionally) a prescribed final heading (paper §6.1, math.md §6.2–6.4).
struct DockParams {
  Vec3 target{50.0, 20.0, -50.0};  ///< P0 in {0} [m] (paper's example object O)
  double final_heading{kPi / 2};   ///< φ0 [rad]
  bool constrained{true};          ///< false: the paper's mode 1, straight LOS, any final heading
  DockMethod method{DockMethod::kBrokenLine};
  TurnRequest turn{TurnRequest::kAuto};
  double segment_length{2.5};               ///< R_L [m]
  double turn_angle{DegToRad(20.0)};        ///< |φ_Δ| per vertex [rad]
  double braking_length{2.5};               ///< R_b, length of the braking leg P1 → P0 [m]
  double circle_radius{7.2};                ///< R_c [m]
  double cruise_speed{1.0};                 ///< speed on the approach [m/s]
  double creep_speed{0.1};                  ///< final creep speed on the braking leg [m/s]
  double approach_length{25.0};             ///< L_a, straight final approach on the docking axis before P1 [m]
  double approach_speed{0.3};               ///< speed on the final approach; the braking profile starts from it [m/s]
  double position_tolerance{0.5};           ///< success: |p − P0| ≤ this [m]
  double speed_tolerance{0.05};             ///< success: |v| ≤ this [m/s]
  double heading_tolerance{DegToRad(3.0)};  ///< success: |φ − φ0| ≤ this (constrained only) [rad]
  bool allow_staging{true};                 ///< plan via a staging point when the start is too close
  double hold{120.0};                       ///< station keeping at P0 before the docking counts as done [s]
  double hold_bandwidth{0.2};               ///< natural frequency of the station-keeping position loop [rad/s]
  double arrival_speed_share{0.6};          ///< arrival needs the estimated speed below this share of speed_tolerance
  double arrival_position_share{0.6};       ///< free final heading: arrival within this share of position_tolerance
  double arrival_heading_share{0.5};        ///< preset heading: arrival within this share of heading_tolerance
  double reapproach_length{25.0};           ///< a re-approach backs off to this distance behind P0 (at least R_b) [m]
  FinalHeadingPolicy final_heading_policy{FinalHeadingPolicy::kExact};
  double final_heading_change_max{kPi};  ///< into_current: the largest change from φ0 accepted [rad]
  double spiral_climb{DegToRad(30.0)};  ///< steepest first leg; a steeper height change is a spiral at this slope [rad]
  double spiral_radius{10.0};           ///< radius of the height-change spiral [m]

  /// The estimated speed below which the vehicle counts as arrived at P0 [m/s].
  double arrival_speed() const { return arrival_speed_share * speed_tolerance; }
  /// The distance from P0 within which the vehicle counts as arrived [m]: with a free final
  /// heading a share of the tolerance (the vectored hold homes onto P0 from anywhere near it), with
  /// a preset one the tolerance itself (at rest it has no authority across the axis, docs/guidance.md §12.5).
  double arrival_position() const {
    return constrained ? position_tolerance : arrival_position_share * position_tolerance;
  }
  /// Preset heading: the heading error within which the vehicle counts as arrived [rad]; stopped at
  /// P0 outside it, the preset hold first turns the hull at rest (docs/guidance.md §12.12).
  double arrival_heading() const { return arrival_heading_share * heading_tolerance; }

  template <class V>
  void Visit(V& v) {
    v.Field("target", target,
            {.unit = "m",
             .bounds = ranges::Coordinate(),
             .doc = "docking point P0 in world coordinates (x, y, z), Y up",
             .source = "paper §6.1 example"});
    v.Angle("final_heading_deg", final_heading,
            {.unit = "deg",
             .bounds = {-360, 360},
             .doc = "required heading phi0 at P0 (counter-clockwise from X0 seen from above)",
             .source = "paper §6.1",
             .range_source = "one turn either way, so a heading can be written in either convention"});
    v.Field(
        "constrained", constrained,
        {.doc = "true: arrive with final_heading; false: paper's mode 1, straight line of sight, no heading constraint",
         .source = "paper §6.1"});
    v.Enum("method", method, std::span<const EnumName<DockMethod>>(kDockMethodNames),
           {.doc = "approach construction: broken_line (paper method 1) or circle (paper method 2)",
            .source = "paper §6.1"});
    v.Enum("turn", turn, std::span<const EnumName<TurnRequest>>(kTurnRequestNames),
           {.doc = "direction of the final turn: auto (shorter), left (counter-clockwise) or right",
            .source = "math.md §6.2"});
    v.Field("segment_length", segment_length,
            {.unit = "m",
             .bounds = ranges::Length(false),
             .doc = "R_L, length of each broken-line segment",
             .source = "paper"});
    v.Angle("turn_angle_deg", turn_angle,
            {.unit = "deg",
             .bounds = {1, 90},
             .doc = "phi_Delta, heading change at each broken-line vertex",
             .source = "paper",
             .range_source = "the broken line turns by this much at each vertex (paper §6.1): below 1° it needs "
                             "hundreds of vertices, beyond 90° a leg folds back on the one before"});
    v.Field("braking_length", braking_length,
            {.unit = "m",
             .bounds = ranges::Length(false),
             .doc = "R_b, length of the braking leg P1 -> P0",
             .source = "math.md §6.4"});
    v.Field("circle_radius", circle_radius,
            {.unit = "m",
             .bounds = ranges::Length(false),
             .doc = "R_c, radius of the contour arc of the circle method",
             .source = "math.md §9"});
    v.Field("cruise_speed", cruise_speed,
            {.unit = "m/s",
             .bounds = ranges::Speed(false),
             .doc = "speed set-point on the approach; the braking profile starts from it",
             .source = "math.md §6.4"});
    v.Field("approach_length", approach_length,
            {.unit = "m",
             .bounds = ranges::Length(true),
             .doc = "L_a, straight final approach on the docking axis (after the broken line, the circle or the line "
                    "of sight) before the braking leg, so that sway, heave and heading transients die out before the "
                    "stop; 0: the paper's geometry",
             .source = "docs/guidance.md §11"});
    v.Field("approach_speed", approach_speed,
            {.unit = "m/s",
             .bounds = ranges::Speed(false),
             .doc = "speed set-point on the final approach; the braking profile starts from it",
             .source = "docs/guidance.md §11"});
    v.Field("creep_speed", creep_speed,
            {.unit = "m/s",
             .bounds = ranges::Speed(true),
             .doc = "smallest speed set-point on the braking leg before the stop",
             .source = "math.md §6.4"});
    v.Field("position_tolerance", position_tolerance,
            {.unit = "m",
             .bounds = ranges::Length(false),
             .doc = "docking succeeds within this distance of P0",
             .source = "brief"});
    v.Field(
        "speed_tolerance", speed_tolerance,
        {.unit = "m/s", .bounds = ranges::Speed(false), .doc = "docking succeeds below this speed", .source = "brief"});
    v.Angle("heading_tolerance_deg", heading_tolerance,
            {.unit = "deg",
             .bounds = {0, 180, true, false},
             .doc = "docking succeeds within this heading error (constrained docking only)",
             .source = "brief",
             .range_source = "an angle error is at most half a turn; positive, since 0 can never be met"});
    v.Field(
        "hold", hold,
        {.unit = "s",
         .bounds = ranges::Time(true),
         .doc = "after arriving within the tolerances, keep station at P0 this long, within them all the time, before "
                "the docking counts as complete (0: complete on arrival); leaving them for 2 s starts a re-approach",
         .source = "docs/guidance.md §12"});
    v.Field("hold_bandwidth", hold_bandwidth,
            {.unit = "rad/s",
             .bounds = {0.0, 2.0, true, false},
             .doc = "natural frequency of the critically damped station-keeping position loop; the heading loop runs "
                    "1.5x faster",
             .source = "math.md §6.6",
             .range_source = "positive; above 2 rad/s the loop would be faster than the 10 Hz-sampled navigation and "
                             "the propeller's reversal allow"});
    v.Field("arrival_speed_share", arrival_speed_share,
            {.unit = "",
             .bounds = {0.0, 1.0, true, false},
             .doc = "the arrival at P0 (start of the hold) needs the estimated speed below this share of "
                    "speed_tolerance, a margin for the navigation estimate's speed error (1: the tolerance itself)",
             .source = "docs/guidance.md §12.2",
             .range_source = "positive, or the vehicle could never arrive; above 1 the arrival would admit speeds the "
                             "success criterion refuses"});
    v.Field(
        "arrival_position_share", arrival_position_share,
        {.unit = "",
         .bounds = {0.0, 1.0, true, false},
         .doc = "free final heading only: the arrival at P0 (start of the hold) needs the vehicle within this share "
                "of position_tolerance; until then it homes onto P0, so that the hold does not begin at the edge "
                "of the tolerance (1: the tolerance itself)",
         .source = "docs/guidance.md §12.5",
         .range_source = "positive, or the vehicle could never arrive; above 1 the arrival would admit positions the "
                         "success criterion refuses"});
    v.Field(
        "arrival_heading_share", arrival_heading_share,
        {.unit = "",
         .bounds = {0.0, 1.0, true, false},
         .doc = "preset heading only: the arrival at P0 (start of the hold) needs the heading within this share "
                "of heading_tolerance; stopped at P0 within position_tolerance but outside it, the vehicle first "
                "turns at rest with the station-keeping thrust, before the hold begins (1: the tolerance itself)",
         .source = "docs/guidance.md §12.12",
         .range_source = "positive, or the vehicle could never arrive; above 1 the arrival would admit headings the "
                         "success criterion refuses"});
    v.Field("reapproach_length", reapproach_length,
            {.unit = "m",
             .bounds = ranges::Length(true),
             .doc = "a re-approach (after a stop, a drift or a hold outside the tolerances) reverses along the docking "
                    "axis to this distance behind P0, or to P1 if that is farther, and comes in again at "
                    "approach_speed; the straight run-in lines the vehicle up again",
             .source = "docs/guidance.md §12.12"});
    v.Enum("final_heading_policy", final_heading_policy,
           std::span<const EnumName<FinalHeadingPolicy>>(kFinalHeadingPolicyNames),
           {.doc = "preset heading only: when, on the braking leg at the target's height, the estimated current is "
                   "clearly more across final_heading than the vehicle can hold at rest, exact refuses the docking "
                   "there with the reason, into_current "
                   "gives up the heading and docks with the nose into the current (free-heading hold), attempt "
                   "reports the prediction and flies on with the heading",
            .source = "math.md §6.8"});
    v.Angle("final_heading_change_max_deg", final_heading_change_max,
            {.unit = "deg",
             .bounds = {0, 180, true, false},
             .doc = "into_current only: the largest change from final_heading accepted; a current that needs more is "
                    "refused as with exact (180: any heading the current imposes)",
             .source = "math.md §6.8",
             .range_source = "a heading change is at most half a turn; positive, or into_current would never apply"});
    v.Angle("spiral_climb_deg", spiral_climb,
            {.unit = "deg",
             .bounds = {1, 60},
             .doc = "steepest flight-path angle the first leg (the one that carries the height change) is planned "
                    "with; a steeper height change is flown first, on a spiral at this angle next to the start, and "
                    "the docking is planned from where the spiral ends at the target's height",
             .source = "docs/guidance.md §5.1",
             .range_source = "at least 1°, or every height change would spiral; at most 60°, beyond which the "
                             "steady climb needs more than the top speed of this vehicle class"});
    v.Field("spiral_radius", spiral_radius,
            {.unit = "m",
             .bounds = ranges::Length(false),
             .doc = "radius of the height-change spiral (at least the turn radius at the spiral's speed)",
             .source = "docs/guidance.md §5.1"});
    v.Field("allow_staging", allow_staging,
            {.doc = "when no plan exists from the start (too close to P0), fly to a staging point on the approach axis "
                    "first; false: the plan fails with a status",
             .source = "math.md §6.2"});
  }
};

/// Straight line-of-sight legs through a list of points.
struct WaypointsParams {
  std::vector<Vec3> points{};  ///< waypoints in {0} [m]
  double speed{1.0};           ///< speed set-point [m/s]
  double acceptance{1.0};      ///< a waypoint is reached within this 3-D distance [m]

  template <class V>
  void Visit(V& v) {
    v.Field("points", points,
            {.unit = "m",
             .bounds = ranges::Coordinate(),
             .doc = "waypoints (x, y, z) in world coordinates, flown in order",
             .source = "user"});
    v.Field("speed", speed,
            {.unit = "m/s", .bounds = ranges::Speed(false), .doc = "speed set-point", .source = "paper §6.2"});
    v.Field("acceptance", acceptance,
            {.unit = "m",
             .bounds = ranges::Length(false),
             .doc = "a waypoint counts as reached within this 3-D distance",
             .source = "math.md §6.1"});
  }
};

enum class PathKind { kPolyline, kHelix };
inline constexpr std::array<EnumName<PathKind>, 2> kPathKindNames{
    {{PathKind::kPolyline, "polyline"}, {PathKind::kHelix, "helix"}}};

enum class HelixAxis { kVertical, kX0 };
inline constexpr std::array<EnumName<HelixAxis>, 2> kHelixAxisNames{
    {{HelixAxis::kVertical, "vertical"}, {HelixAxis::kX0, "x0"}}};

/// How the speed set-point is derived on a path.
enum class PathSpeedMode { kAlongPath, kX0Component };
inline constexpr std::array<EnumName<PathSpeedMode>, 2> kPathSpeedModeNames{
    {{PathSpeedMode::kAlongPath, "along_path"}, {PathSpeedMode::kX0Component, "x0_component"}}};

/// A helix (climbing turn). Vertical axis: circles in the horizontal plane, climbing along Y0.
/// X0 axis: a corkscrew advancing along X0, circling in the (Y0, −Z0) plane.
struct HelixParams {
  Vec3 centre{0.0, 0.0, 0.0};                 ///< point on the axis at the start of the helix [m]
  double radius{10.0};                        ///< [m]
  double climb_per_turn{10.0};                ///< advance along the axis per full turn (Y0 up or +X0) [m]
  double turns{2.0};                          ///< number of turns
  double start_angle{-kPi / 2};               ///< angle of the start point about the axis [rad]
  TurnRequest direction{TurnRequest::kLeft};  ///< left = counter-clockwise seen from +axis
  HelixAxis axis{HelixAxis::kVertical};

  template <class V>
  void Visit(V& v) {
    v.Field("centre", centre,
            {.unit = "m",
             .bounds = ranges::Coordinate(),
             .doc = "point on the helix axis level with the start point",
             .source = "user"});
    v.Field("radius", radius, {.unit = "m", .bounds = ranges::Length(false), .doc = "helix radius", .source = "user"});
    v.Field("climb_per_turn", climb_per_turn,
            {.unit = "m",
             .bounds = ranges::Coordinate(),
             .doc = "advance along the axis per turn (negative: descend / move towards -X0)",
             .source = "user"});
    v.Field("turns", turns,
            {.unit = "",
             .bounds = {0.0, 100.0, true, false},
             .doc = "number of turns",
             .source = "user",
             .range_source = "a helix of 100 turns is a 100-lap survey; positive, since 0 turns is no path"});
    v.Angle("start_angle_deg", start_angle,
            {.unit = "deg",
             .bounds = {-360, 360},
             .doc = "angle of the start point about the axis (vertical axis: from X0 towards -Z0; x0 axis: from Y0 "
                    "towards -Z0)",
             .source = "user",
             .range_source = "an angle about an axis: one turn either way, so it can be written in either convention"});
    v.Enum("direction", direction, std::span<const EnumName<TurnRequest>>(kTurnRequestNames),
           {.doc = "left (counter-clockwise seen from the +axis side) or right; auto means left", .source = "user"});
    v.Enum("axis", axis, std::span<const EnumName<HelixAxis>>(kHelixAxisNames),
           {.doc = "helix axis: vertical (climbing turn) or x0 (corkscrew along X0)", .source = "user"});
  }
};

/// A 3-D path to follow (paper §6.2, Fig. 11).
struct PathParams {
  PathKind kind{PathKind::kPolyline};
  std::vector<Vec3> points{};  ///< polyline vertices [m]
  HelixParams helix{};
  PathSpeedMode speed_mode{PathSpeedMode::kX0Component};
  double speed{1.0};                       ///< X0 component or along-path speed [m/s]
  double speed_max{1.5};                   ///< cap on the along-path speed set-point [m/s]
  double sample_spacing{0.25};             ///< curves are sampled into a polyline at this spacing [m]
  double corner_turn_min{DegToRad(20.0)};  ///< polyline vertices turning more than this get an arc [rad]
  double corner_deviation{0.5};            ///< the corner arc stays this close to the polyline [m]
  double corner_lookahead{2.0};            ///< LOS lookahead on a corner arc and one lookahead after it [m]

  template <class V>
  void Visit(V& v) {
    v.Enum("kind", kind, std::span<const EnumName<PathKind>>(kPathKindNames),
           {.doc = "path type: polyline through points or a parametric helix", .source = "paper §6.2"});
    v.Field("points", points,
            {.unit = "m",
             .bounds = ranges::Coordinate(),
             .doc = "polyline vertices (x, y, z) in world coordinates",
             .source = "user"});
    v.Group("helix", helix);
    v.Enum("speed_mode", speed_mode, std::span<const EnumName<PathSpeedMode>>(kPathSpeedModeNames),
           {.doc = "x0_component: hold the X0 component of velocity at speed (paper); along_path: hold the speed along "
                   "the path",
            .source = "paper §6.2"});
    v.Field("speed", speed,
            {.unit = "m/s",
             .bounds = ranges::Speed(false),
             .doc = "speed set-point (meaning per speed_mode)",
             .source = "paper §6.2 (1 m/s)"});
    v.Field(
        "speed_max", speed_max,
        {.unit = "m/s",
         .bounds = ranges::Speed(false),
         .doc = "cap on the along-path speed set-point (x0_component mode divides by the path's X0 direction cosine)",
         .source = "math.md §7 (v_max = 1.9 m/s at T_max)"});
    v.Field(
        "sample_spacing", sample_spacing,
        {.unit = "m",
         .bounds = {0.01, 10.0},
         .doc = "parametric curves are sampled into a polyline at this arc-length spacing",
         .source = "docs/guidance.md §8",
         .range_source =
             "the polyline that samples a curve must follow its curvature (docs/guidance.md §8): 1 cm to 10 m covers "
             "radii from metres to kilometres without a list beyond the 10,000-element limit for ordinary paths"});
    v.Angle(
        "corner_turn_min_deg", corner_turn_min,
        {.unit = "deg",
         .bounds = {0, 180},
         .doc =
             "polyline vertices whose direction changes by more than this are flown on a circular arc tangent to both "
             "segments (the guidance steers on the arc, deviations are still measured from the polyline); 180: never",
         .source = "docs/guidance.md §8.1",
         .range_source = "a change of direction lies between 0 and 180 degrees"});
    v.Field(
        "corner_lookahead", corner_lookahead,
        {.unit = "m",
         .bounds = ranges::Length(false),
         .doc = "lookahead of the path LOS from the start of a corner arc to controller.guidance.lookahead past its "
                "end, where the sway left by the turn would otherwise carry the vehicle across the next segment",
         .source = "docs/guidance.md §8.1"});
    v.Field("corner_deviation", corner_deviation,
            {.unit = "m",
             .bounds = ranges::Length(false),
             .doc = "largest distance of a corner arc from the polyline, R (1 - cos(theta/2)); a corner whose arc "
                    "would need a radius below the vehicle's smallest turn radius is refused before the run",
             .source = "docs/guidance.md §8.1"});
  }
};

/// The mission (YAML `mission`).
struct MissionParams {
  MissionType type{MissionType::kDock};
  DockParams dock{};
  WaypointsParams waypoints{};
  PathParams path{};

  template <class V>
  void Visit(V& v) {
    v.Enum("type", type, std::span<const EnumName<MissionType>>(kMissionTypeNames),
           {.doc = "open_loop (no guidance), waypoints, dock or path", .source = "paper §6"});
    v.Group("dock", dock);
    v.Group("waypoints", waypoints);
    v.Group("path", path);
  }
};

}  // namespace swan
