#pragma once
/// Line-of-sight guidance (paper §6.1, math.md §6.1, §7).
///
/// Horizontal geometry is done in the working coordinates (ξ, ζ) = (X0, −Z0), in which heading φ
/// points along h(φ) = (cos φ, sin φ) and the left normal is n_L(φ) = (−sin φ, cos φ).
/// Corrections to the paper used here (docs/guidance.md §4):
///   * φ* = atan2(Δζ, Δξ) instead of −atan(Δz/Δx) with a quadrant fix-up;
///   * ψ* = atan2(Δy, horizontal range) instead of atan(Δy/Δx).
#include <Eigen/Core>

#include "swan/common/angles.hpp"
#include "swan/common/params.hpp"
#include "swan/common/ranges.hpp"
#include "swan/common/types.hpp"

namespace swan {

using Vec2 = Eigen::Vector2d;

/// LOS and path-following settings (YAML `controller.guidance`).
struct GuidanceParams {
  double lookahead{5.0};                   ///< Δ [m]
  double acceptance{1.0};                  ///< R_acc, switching radius [m]
  double turn_hysteresis{DegToRad(10.0)};  ///< keep the turn direction while |e_φ| > π − this [rad]
  double min_speed_margin{0.7};            ///< the min-speed bound uses margin·δd,max
  double behind_thrust{15.0};              ///< thrust while the target is behind (|e_φ| > π/2) [N]
  double depth_lookahead{5.0};             ///< horizontal lookahead of the depth-keeping pitch law [m]
  double level_length{10.0};               ///< the first docking leg ends its height change this far before its end [m]
  double level_pitch_gain{0.15};           ///< α = 0 branch: ψ* = −gain·(y_d − y) + … [rad/m]
  double level_pitch_max{DegToRad(6.0)};   ///< level legs: |ψ*| limit [rad]
  double level_heave_gain{1.5};            ///< level legs: ψ* += gain·v_b,y (heave damping) [rad/(m/s)]
  bool level_depth_los{true};              ///< level docking legs: vertical LOS with α̂ (false: level_pitch law)
  bool slip_compensation{true};            ///< steer course and flight-path angle, not heading and pitch
  double slip_filter_time{2.0};            ///< time constant of the sideslip / angle-of-attack filter [s]
  double slip_min_speed{0.2};              ///< below this speed the slip estimates decay to 0 [m/s]
  bool path_tangent_los{true};             ///< paths: tangent-relative LOS (false: carrot point Δ ahead)
  double path_tangent_lead{1.0};           ///< paths: the tangent is taken this far ahead of the projection [m]
  double low_branch_alpha_max{DegToRad(3.0)};  ///< straight legs fly the α ≈ 0 branch while its |α| is below this [rad]

  template <class V>
  void Visit(V& v) {
    v.Field("lookahead", lookahead,
            {.unit = "m",
             .bounds = ranges::Length(false),
             .doc = "lookahead distance Delta of the segment/path-following LOS law",
             .source = "math.md §9"});
    v.Field("acceptance", acceptance,
            {.unit = "m",
             .bounds = ranges::Length(false),
             .doc = "R_acc: switch to the next leg this far before its end",
             .source = "math.md §9"});
    v.Angle(
        "turn_hysteresis_deg", turn_hysteresis,
        {.unit = "deg",
         .bounds = {0, 90},
         .doc = "keep the previous turn direction while the heading error is within this of +-180 deg",
         .source = "math.md §6.1",
         .range_source =
             "up to a quarter turn of hysteresis; more would keep a turn direction that points away from the target"});
    v.Field("min_speed_margin", min_speed_margin,
            {.unit = "",
             .bounds = {0.0, 1.0, true, false},
             .doc = "pitch set-points are clamped to psi_max(v) computed with this fraction of delta_d_max",
             .source = "math.md §7",
             .range_source = "a fraction of the bound psi_max(v); positive, since 0 would forbid every pitch"});
    v.Field("behind_thrust", behind_thrust,
            {.unit = "N",
             .bounds = ranges::Force(true),
             .doc = "manoeuvring thrust while the target is behind (|heading error| > 90 deg); the heading deflection "
                    "is then saturated",
             .source = "math.md §6.1"});
    v.Field("depth_lookahead", depth_lookahead,
            {.unit = "m",
             .bounds = ranges::Length(false),
             .doc = "lookahead of the vertical LOS law gamma* = gamma_line - atan(e_y/depth_lookahead) on every leg",
             .source = "docs/guidance.md §4"});
    v.Field("level_length", level_length,
            {.unit = "m",
             .bounds = ranges::Length(true),
             .doc = "the first docking leg completes its climb or dive this far (at most half the leg) before its end, "
                    "and flies the rest level at the cruise speed, so the vehicle enters the next leg settled",
             .source = "docs/guidance.md §5"});
    v.Field("level_pitch_gain", level_pitch_gain,
            {.unit = "rad/m",
             .bounds = ranges::SignedGain(),
             .doc = "depth keeping on the alpha = 0 branch (the final approach and braking legs; all level legs when "
                    "level_depth_los is false): psi* = -gain*(y_d - y) + level_heave_gain*v_b,y (nose slightly down, "
                    "thrust tilted up, to climb)",
             .source = "docs/guidance.md §4.1, §11"});
    v.Field("level_heave_gain", level_heave_gain,
            {.unit = "rad/(m/s)",
             .bounds = ranges::SignedGain(),
             .doc = "heave damping on the level (alpha = 0 branch) legs: psi* += gain*v_b,y; a sinking hull (v_b,y < "
                    "0) is pitched nose down, which tilts the thrust up and stops the sink that quadratic drag alone "
                    "removes only slowly",
             .source = "docs/guidance.md §11"});
    v.Angle("level_pitch_max_deg", level_pitch_max,
            {.unit = "deg",
             .bounds = {0, 30},
             .doc = "limit of the depth-keeping pitch of level_pitch_gain / level_heave_gain",
             .source = "docs/guidance.md §4.1, §11",
             .range_source = "depth keeping works at small pitch (docs/guidance.md §4.1); 30° is beyond it"});
    v.Field("level_depth_los", level_depth_los,
            {.doc = "level docking legs: true keeps depth with the vertical LOS gamma* = atan((y_d - "
                    "y)/depth_lookahead) plus the filtered angle of attack (the nose-up branch, as on a path); false "
                    "uses the small nose-down law of level_pitch_gain / level_pitch_max",
             .source = "docs/guidance.md §11"});
    v.Field("slip_compensation", slip_compensation,
            {.doc = "true: guidance laws give course and flight-path angles and the measured sideslip / angle of "
                    "attack (low-pass filtered) is added to make the heading and pitch set-points; false: they are "
                    "used as heading and pitch directly",
             .source = "docs/guidance.md §4.1"});
    v.Field("slip_filter_time", slip_filter_time,
            {.unit = "s",
             .bounds = ranges::Time(false),
             .doc = "time constant of the low-pass filter on the measured sideslip and angle of attack (acts as "
                    "integral action on the course and flight-path errors)",
             .source = "docs/guidance.md §4.1"});
    v.Field(
        "path_tangent_los", path_tangent_los,
        {.doc =
             "paths: true steers chi* = chi_path - atan(e/lookahead), gamma* = gamma_path - atan(e_y/depth_lookahead) "
             "relative to the path tangent (does not cut curves); false aims at the path point lookahead ahead",
         .source = "docs/guidance.md §11"});
    v.Field("path_tangent_lead", path_tangent_lead,
            {.unit = "m",
             .bounds = ranges::Length(true),
             .doc = "paths: the path tangent used by the tangent LOS is taken this far ahead of the closest point "
                    "(anticipates the turn for the attitude loop's lag)",
             .source = "docs/guidance.md §11"});
    v.Angle("low_branch_alpha_max_deg", low_branch_alpha_max,
            {.unit = "deg",
             .bounds = {0, 10},
             .doc = "straight path segments whose slope the low (alpha near 0) branch of steady flight can fly with "
                    "|alpha| at most this are flown on it, with the level_pitch law about the model's pitch for the "
                    "slope; steeper legs fly the nose-up branch with the measured angle of attack; 0: only level legs",
             .source = "docs/guidance.md §4.2, math.md §7.1",
             .range_source = "an angle of attack the hull flies with small-angle cross-flow drag: beyond 10 degrees "
                             "the quadratic model of math.md §7.1 no longer holds"});
    v.Field("slip_min_speed", slip_min_speed,
            {.unit = "m/s",
             .bounds = ranges::Speed(true),
             .doc = "below this speed over ground the slip estimates decay to zero (the angles are undefined at rest)",
             .source = "docs/guidance.md §4.1"});
  }
};

/// (ξ, ζ) = (x, −z) of a world point.
inline Vec2 ToPlane(const Vec3& p_0) { return {p_0.x(), -p_0.z()}; }
/// World point at height y of a plane point.
inline Vec3 FromPlane(const Vec2& q, double y) { return {q.x(), y, -q.y()}; }
inline Vec2 HeadingDir(double phi) { return {std::cos(phi), std::sin(phi)}; }
inline Vec2 LeftNormal(double phi) { return {-std::sin(phi), std::cos(phi)}; }
inline double Bearing(const Vec2& d) { return std::atan2(d.y(), d.x()); }

struct LosSetpoint {
  double heading{0.0};  ///< φ* [rad], in (−π, π]
  double pitch{0.0};    ///< ψ* [rad]
};

/// Straight LOS from p to target, both in {0} (math.md §6.1):
///   φ* = atan2(ζ_d − ζ, ξ_d − ξ),  ψ* = atan2(y_d − y, hypot(Δξ, Δζ)).
LosSetpoint LosToPoint(const Vec3& p_0, const Vec3& target_0);

/// Where the vehicle is relative to the segment a → b (horizontal plane).
struct SegmentTrack {
  double course{0.0};       ///< α, direction of a → b [rad]
  double along{0.0};        ///< s, distance along the segment from a [m]
  double cross_track{0.0};  ///< e, positive when the vehicle is left of the path [m]
  double length{0.0};       ///< |b − a| [m]
  double heading_ref{0.0};  ///< φ* = α − atan(e/Δ) [rad]
};
/// Lookahead LOS on a segment (Breivik & Fossen; math.md §6.1). Precondition: a ≠ b.
SegmentTrack TrackSegment(const Vec2& p, const Vec2& a, const Vec2& b, double lookahead);

/// Where the vehicle is relative to a circular arc around c of radius r flown in direction turn
/// (+1 counter-clockwise/left, −1 clockwise/right).
struct ArcTrack {
  double angle{0.0};        ///< polar angle of p about c [rad]
  double cross_track{0.0};  ///< e = turn·(r − |p − c|), positive left of the path [m]
  double heading_ref{0.0};  ///< φ* = χ − atan(e/Δ), χ = angle + turn·π/2 [rad]
};
ArcTrack TrackArc(const Vec2& p, const Vec2& c, double r, int turn, double lookahead);

/// Turn-direction hysteresis near |e_φ| ≈ π (math.md §6.1): while |e| > π − band the sign of the
/// previous turn is kept, so the command does not chatter between hard left and hard right.
class TurnHysteresis {
 public:
  explicit TurnHysteresis(double band) : band_(band) {}
  void Reset() { sign_ = 0; }
  /// Takes a wrapped error e ∈ (−π, π] and returns the error to act on (may exceed π in magnitude).
  double Apply(double e);
  int sign() const { return sign_; }

 private:
  double band_;
  int sign_{0};
};

/// Clamp ψ* to ±ψ_max [rad].
inline double ClampPitch(double pitch_ref, double pitch_max) {
  return pitch_ref > pitch_max ? pitch_max : (pitch_ref < -pitch_max ? -pitch_max : pitch_ref);
}

}  // namespace swan
