#pragma once
/// Docking planner (paper §6.1, math.md §6.2–6.4). All geometry is in the horizontal plane of the
/// target, in (ξ, ζ) = (X0, −Z0). The plan is built once, at mission start, from the actual start
/// point; it may allocate. Nothing here runs inside the control step.
///
/// Corrections to the paper used here (docs/guidance.md §5):
///   * broken-line termination uses |wrap_π(φ_A − φ_n)| ≤ |φ_Δ| (the paper's sign split fails
///     for small angles of opposite sign);
///   * the tangent point is T = A + L_t (cos χ, sin χ) with χ = atan2(C − A) − turn·γ (the paper
///     omits the A offset and uses a quadrant-ambiguous atan).
#include <string>
#include <vector>

#include "swan/control/guidance.hpp"
#include "swan/control/mission_params.hpp"

namespace swan {

/// Outcome of planning a mission (docking, path or waypoints).
enum class PlanStatus {
  kOk,
  kStartInsideTurningCircle,  ///< circle method: start inside the turning circle, no staging
  kNoTermination,             ///< broken line: construction did not close (start too close), no staging
  kStartAtTarget,             ///< start coincides with the target in the horizontal plane
  kPitchBeyondLimit,          ///< a leg climbs/dives steeper than ψ_max at the mission speed
  kSpeedBeyondLimit,          ///< the required speed exceeds what the vehicle can reach
  kCornerTooSharp,            ///< a path corner needs a tighter turn than the vehicle can make
  kEmptyPath,                 ///< no points, or a path of zero length
  kInvalidRequest,            ///< parameters that make no plan (e.g. zero turn angle)
  kNotPlanned,                ///< Start() not called yet, or open-loop mission
};
const char* PlanStatusName(PlanStatus s);

/// Broken line built backwards from P0 (math.md §6.2). turn_step = φ_Δ as used in the backward
/// recursion φ_{i+1} = φ_i + turn_step: > 0 gives right (clockwise) turns in forward time.
struct BrokenLine {
  PlanStatus status{PlanStatus::kNotPlanned};
  std::vector<Vec2> vertices;    ///< P_0 … P_n
  std::vector<double> headings;  ///< headings[i] = heading flown on P_i → P_{i−1}, wrapped; [0] = φ0
  int n{0};
  double entry_heading{0.0};  ///< φ_A, heading of the first leg A → P_n [rad]
  double length{0.0};         ///< n·R_L + |P_n − A| [m]
};
BrokenLine BuildBrokenLine(const Vec2& a, const Vec2& p0, double phi0, double segment_length, double turn_step);

/// Circle–tangent construction (math.md §6.3); turn = +1 left/counter-clockwise arc, −1 right.
struct CircleApproach {
  PlanStatus status{PlanStatus::kNotPlanned};
  int turn{+1};
  Vec2 p1{Vec2::Zero()};       ///< start of the braking leg
  Vec2 centre{Vec2::Zero()};   ///< C
  Vec2 tangent{Vec2::Zero()};  ///< T (the paper's P_n1)
  double radius{0.0};          ///< R_c [m]
  double course{0.0};          ///< χ, heading of A → T [rad]
  double sweep{0.0};           ///< arc angle flown T → P1, in [0, 2π) [rad]
  double tangent_length{0.0};  ///< L_t = |T − A| [m]
  double length{0.0};          ///< L_t + R_c·sweep + R_b [m]
};
CircleApproach BuildCircleApproach(const Vec2& a, const Vec2& p0, double phi0, double braking_length, double radius,
                                   int turn);

enum class LegKind {
  kTransit,  ///< straight 3-D LOS to `to` (carries the depth change)
  kLine,     ///< segment following from → to in the target's plane
  kArc,      ///< contour on the circle (centre, radius, turn) from `from` over `sweep`
  kBraking,  ///< segment following P1 → P0 with the braking speed profile
  kSpiral,   ///< height change on the circle (centre, radius, turn) at slope `climb`, left at `to`
};

struct Leg {
  LegKind kind{LegKind::kTransit};
  Vec2 from{Vec2::Zero()};
  Vec2 to{Vec2::Zero()};
  Vec2 centre{Vec2::Zero()};
  double radius{0.0};
  int turn{0};
  double sweep{0.0};
  double length{0.0};    ///< horizontal length [m]
  bool approach{false};  ///< the straight final approach on the docking axis before the braking leg
  double climb{0.0};     ///< kSpiral: the flight-path angle of the height change, unsigned [rad]
};

/// A docking plan, exposed for plotting and telemetry.
struct DockingPlan {
  PlanStatus status{PlanStatus::kNotPlanned};
  DockMethod method{DockMethod::kBrokenLine};
  bool constrained{true};
  bool staged{false};         ///< a staging point was needed
  int turn{0};                ///< +1 left, −1 right, 0 straight (unconstrained)
  Vec3 start{Vec3::Zero()};   ///< A [m]
  Vec3 target{Vec3::Zero()};  ///< P0 [m]
  double final_heading{0.0};  ///< φ0 actually used (unconstrained: bearing A → P0) [rad]
  Vec2 staging_point{Vec2::Zero()};
  bool spiral{false};        ///< the height change is flown first, on the spiral that is legs[0]
  BrokenLine broken_line{};  ///< broken-line method (from the start or the staging point)
  CircleApproach circle{};   ///< circle method
  std::vector<Leg> legs;     ///< what is flown, in order; the last leg is kBraking
  double length{0.0};        ///< sum of the legs' horizontal lengths [m]
};

/// Plans a docking from start A (world). With approach_length L_a > 0 the construction ends at
/// P0 − L_a·h(φ0) and is followed by a straight final approach (Leg::approach) to
/// P1 = P0 − R_b·h(φ0) and the braking leg P1 → P0, all on the docking axis (docs/guidance.md §11). Picks the shorter
/// turn direction unless one is requested; falls back to a staging point on the approach axis when the start is too
/// close (if allowed).
DockingPlan PlanDocking(const DockParams& p, const Vec3& start);

/// The part of the first leg over which its height change is flown: all of it but the level end
/// min(level_length, half the leg) (docs/guidance.md §4.1) [m].
double ClimbLength(double leg_length, double level_length);
/// Slope of the first leg's height change: the height from `start` to P0 over the leg's length
/// less the level end min(level_length, half the leg) (docs/guidance.md §4.1) [rad].
double FirstLegClimb(const DockingPlan& plan, double start_y, double level_length);
/// The plan a mission flies (docs/guidance.md §5.1): PlanDocking from `start`, unless its first
/// leg would climb or dive steeper than p.spiral_climb. Then the height is changed first on a
/// spiral of p.spiral_radius through the start, tangent to `start_heading` and turning towards
/// the target, and the docking is planned from the spiral's exit E at the target's height; E is
/// where the circle's tangent points at that plan's first way point.
DockingPlan PlanMissionDocking(const DockParams& p, const Vec3& start, double start_heading, double level_length);
/// Circumradius of the broken-line polygon, R_L / (2 sin(|φ_Δ|/2)) [m].
double PolygonRadius(double segment_length, double turn_angle);

}  // namespace swan
