#pragma once
/// 3-D path following (paper §6.2, Fig. 11). A path is a polyline of 3-D points in {0}; a
/// parametric curve (helix) is sampled into one at PathParams::sample_spacing. The path is built
/// once (it allocates); projection and look-ups do not allocate.
#include <string>
#include <vector>

#include "swan/control/docking.hpp"
#include "swan/control/guidance.hpp"
#include "swan/control/mission_params.hpp"

namespace swan {

/// Closest point of the path to a position.
struct PathProjection {
  int segment{0};     ///< index of the sampled segment [i, i+1]
  double along{0.0};  ///< arc length s of the closest point [m]
  Vec3 closest{Vec3::Zero()};
  double distance{0.0};  ///< 3-D cross-track error |p − closest| [m]
};

/// Most points a sampled path may have (docs/reliability.md "Limits"): a million points hold
/// 10 km of path at 1 cm or a 100-turn helix of 150 m radius at 10 cm, in about 40 MB.
inline constexpr double kMaxPathSamples = 1e6;

class Path3 {
 public:
  Path3() = default;
  /// Builds the path; status kEmptyPath for fewer than two distinct points, kInvalidRequest for a
  /// helix with non-positive radius or turns, or a path of more than kMaxPathSamples points.
  static PlanStatus Build(const PathParams& p, Path3& out);
  /// How many points Build samples for `p` (a double: the ranges of the keys allow counts beyond
  /// any integer, e.g. a 100-turn helix of 100 km radius at 1 cm).
  static double SampleCount(const PathParams& p);
  /// From explicit points (consecutive duplicates are dropped).
  static PlanStatus FromPoints(const std::vector<Vec3>& points, Path3& out);

  double length() const { return arc_.empty() ? 0.0 : arc_.back(); }
  const std::vector<Vec3>& points() const { return points_; }
  const std::vector<double>& arc() const { return arc_; }  ///< cumulative arc length at each point [m]
  /// Index of the user's polyline segment (or helix turn) a sampled segment belongs to.
  int SourceIndex(int segment) const { return source_[static_cast<std::size_t>(segment)]; }
  int segment_count() const { return static_cast<int>(points_.size()) - 1; }

  /// Point at arc length s; beyond the ends it extrapolates along the end tangents [m].
  Vec3 PointAt(double s) const;
  /// Unit tangent of the segment containing s.
  Vec3 TangentAt(double s) const;
  Vec3 SegmentTangent(int segment) const;
  /// Global closest-point search (every segment).
  PathProjection Project(const Vec3& p) const;
  /// Local search over segments whose arc range meets [s_hint − window, s_hint + window].
  PathProjection ProjectNear(const Vec3& p, double s_hint, double window) const;

 private:
  static PlanStatus Assemble(const std::vector<Vec3>& points, const std::vector<int>& source, Path3& out);
  int SegmentAt(double s) const;
  PathProjection ProjectRange(const Vec3& p, int first, int last) const;
  std::vector<Vec3> points_;
  std::vector<double> arc_;
  std::vector<int> source_;
};

/// One interior vertex of a polyline and the circular arc that replaces it (math.md §6.5).
struct PathCorner {
  int vertex{-1};                   ///< index into the user's points
  Vec3 point{Vec3::Zero()};         ///< the vertex [m]
  double turn{0.0};                 ///< change of direction θ at the vertex [rad]
  Vec3 in{Vec3::UnitX()};           ///< unit direction of the segment into the vertex
  Vec3 out{Vec3::UnitX()};          ///< unit direction of the segment out of it
  double radius{0.0};               ///< largest arc radius allowed by the deviation and the segments [m]
  double radius_by_deviation{0.0};  ///< deviation/(1 − cos(θ/2)) [m]
  double radius_by_segments{0.0};   ///< half the shorter adjacent segment / tan(θ/2) [m]
};

/// The corners of a polyline that turn by more than `min_turn` [rad]. Each gets the largest arc
/// radius R whose arc stays within `deviation` of the polyline, R (1 − cos(θ/2)) ≤ deviation,
/// and whose tangent points lie within half of each adjacent segment, R tan(θ/2) ≤ half the
/// shorter one (so neighbouring arcs never overlap). Allocates (planning only).
std::vector<PathCorner> FindCorners(const std::vector<Vec3>& points, double min_turn, double deviation);

/// The polyline with each corner replaced by its arc (tangent to both segments, sampled at
/// `spacing`), as points for Path3::FromPoints. Allocates (planning only).
std::vector<Vec3> FilletCorners(const std::vector<Vec3>& points, const std::vector<PathCorner>& corners,
                                double spacing);

/// Lookahead LOS on a path: the set-point aims at the path point Δ ahead of the projection
/// (3-D carrot; φ* and ψ* as LosToPoint).
LosSetpoint PathLos(const Path3& path, const Vec3& p_0, const PathProjection& proj, double lookahead);

/// Tangent-relative lookahead LOS on a path (Breivik & Fossen; docs/guidance.md §11): with χ_p and
/// γ_p the course and flight-path angle of the path tangent taken `lead` [m] ahead of the
/// projection, e the horizontal cross-track error (positive left of the path) and e_y the height
/// above the closest path point,
///   χ* = χ_p − atan(e/Δ),   γ* = γ_p − atan(e_y/Δ_v).
/// Unlike the carrot law it does not cut curves. Returns χ* in .heading and γ* in .pitch [rad].
LosSetpoint PathTangentLos(const Path3& path, const Vec3& p_0, const PathProjection& proj, double lookahead,
                           double vertical_lookahead, double lead);

/// Along-path speed set-point: speed itself (along_path) or speed / t_x so that the X0 component
/// of velocity equals speed (x0_component), capped at speed_max.
double PathSpeedRef(const PathParams& p, const Vec3& tangent);

}  // namespace swan
