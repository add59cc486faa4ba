#include "swan/control/path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swan {

PlanStatus Path3::Assemble(const std::vector<Vec3>& points, const std::vector<int>& source, Path3& out) {
  out = Path3{};
  out.points_.reserve(points.size());
  out.arc_.reserve(points.size());
  out.source_.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (out.points_.empty()) {
      out.arc_.push_back(0.0);
    } else {
      const double step = (points[i] - out.points_.back()).norm();
      if (step < 1e-9) continue;  // drop consecutive duplicates
      out.arc_.push_back(out.arc_.back() + step);
      out.source_.push_back(source[i - 1]);
    }
    out.points_.push_back(points[i]);
  }
  return out.points_.size() < 2 ? PlanStatus::kEmptyPath : PlanStatus::kOk;
}

PlanStatus Path3::FromPoints(const std::vector<Vec3>& points, Path3& out) {
  std::vector<int> source(points.size(), 0);
  for (std::size_t i = 0; i < points.size(); ++i) source[i] = static_cast<int>(i);
  return Assemble(points, source, out);
}

double Path3::SampleCount(const PathParams& p) {
  if (p.kind == PathKind::kPolyline) {
    double n = 1.0;
    for (std::size_t i = 0; i + 1 < p.points.size(); ++i) {
      n += std::max(1.0, std::ceil((p.points[i + 1] - p.points[i]).norm() / p.sample_spacing));
    }
    return n;
  }
  const HelixParams& h = p.helix;
  const double length = std::hypot(h.radius, h.climb_per_turn / kTwoPi) * kTwoPi * h.turns;
  return std::max(8.0, std::ceil(length / p.sample_spacing)) + 1.0;
}

PlanStatus Path3::Build(const PathParams& p, Path3& out) {
  // Bounds the memory and keeps every count below an int's range (the casts below).
  if (!(SampleCount(p) <= kMaxPathSamples)) return PlanStatus::kInvalidRequest;
  if (p.kind == PathKind::kPolyline) {
    // Sample each user segment so that the local projection window works on long segments too.
    std::vector<Vec3> dense;
    std::vector<int> source;
    for (std::size_t i = 0; i + 1 < p.points.size(); ++i) {
      const Vec3 d = p.points[i + 1] - p.points[i];
      const int pieces = std::max(1, static_cast<int>(std::ceil(d.norm() / p.sample_spacing)));
      for (int k = 0; k < pieces; ++k) {
        dense.push_back(p.points[i] + d * (static_cast<double>(k) / pieces));
        source.push_back(static_cast<int>(i));
      }
    }
    if (!p.points.empty()) {
      dense.push_back(p.points.back());
      source.push_back(static_cast<int>(p.points.size()) - 1);
    }
    return Assemble(dense, source, out);
  }
  const HelixParams& h = p.helix;
  if (!(h.radius > 0.0) || !(h.turns > 0.0)) return PlanStatus::kInvalidRequest;
  const double dir = h.direction == TurnRequest::kRight ? -1.0 : 1.0;
  const double per_rad = std::hypot(h.radius, h.climb_per_turn / kTwoPi);
  const double total_angle = kTwoPi * h.turns;
  const int pieces = std::max(8, static_cast<int>(std::ceil(per_rad * total_angle / p.sample_spacing)));
  std::vector<Vec3> dense;
  dense.reserve(static_cast<std::size_t>(pieces) + 1);
  for (int k = 0; k <= pieces; ++k) {
    const double u = total_angle * k / pieces;  // progress angle
    const double th = h.start_angle + dir * u;
    const double c = h.radius * std::cos(th);
    const double s = h.radius * std::sin(th);
    const double climb = h.climb_per_turn * u / kTwoPi;
    dense.push_back(h.axis == HelixAxis::kVertical ? h.centre + Vec3(c, climb, -s) : h.centre + Vec3(climb, c, -s));
  }
  std::vector<int> source(dense.size(), 0);
  for (int k = 0; k <= pieces; ++k) {
    source[static_cast<std::size_t>(k)] = static_cast<int>(std::floor(h.turns * (k + 0.5) / pieces));
  }
  return Assemble(dense, source, out);
}

int Path3::SegmentAt(double s) const {
  const auto it = std::upper_bound(arc_.begin(), arc_.end(), s);
  const int i = static_cast<int>(it - arc_.begin()) - 1;
  return std::clamp(i, 0, segment_count() - 1);
}

Vec3 Path3::SegmentTangent(int segment) const {
  const std::size_t i = static_cast<std::size_t>(segment);
  return (points_[i + 1] - points_[i]) / (arc_[i + 1] - arc_[i]);
}

Vec3 Path3::TangentAt(double s) const { return SegmentTangent(SegmentAt(s)); }

Vec3 Path3::PointAt(double s) const {
  const int i = SegmentAt(s);
  return points_[static_cast<std::size_t>(i)] + (s - arc_[static_cast<std::size_t>(i)]) * SegmentTangent(i);
}

PathProjection Path3::ProjectRange(const Vec3& p, int first, int last) const {
  PathProjection best;
  best.distance = std::numeric_limits<double>::infinity();
  for (int i = first; i <= last; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const Vec3 a = points_[k];
    const double len = arc_[k + 1] - arc_[k];
    const Vec3 t = (points_[k + 1] - a) / len;
    const double along = std::clamp((p - a).dot(t), 0.0, len);
    const Vec3 q = a + along * t;
    const double dist = (p - q).norm();
    if (dist < best.distance) {
      best = {.segment = i, .along = arc_[k] + along, .closest = q, .distance = dist};
    }
  }
  return best;
}

PathProjection Path3::Project(const Vec3& p) const { return ProjectRange(p, 0, segment_count() - 1); }

PathProjection Path3::ProjectNear(const Vec3& p, double s_hint, double window) const {
  return ProjectRange(p, SegmentAt(s_hint - window), SegmentAt(s_hint + window));
}

namespace {

/// The points without consecutive duplicates, with their indices in the input.
void DistinctPoints(const std::vector<Vec3>& points, std::vector<Vec3>& out, std::vector<int>& index) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!out.empty() && (points[i] - out.back()).norm() < 1e-9) continue;
    out.push_back(points[i]);
    index.push_back(static_cast<int>(i));
  }
}

}  // namespace

// math.md §6.5: an arc of radius R tangent to both segments leaves them R tan(θ/2) before and
// after the vertex; its midpoint lies R (1 − cos(θ/2)) from either segment.
std::vector<PathCorner> FindCorners(const std::vector<Vec3>& points, double min_turn, double deviation) {
  std::vector<Vec3> p;
  std::vector<int> index;
  DistinctPoints(points, p, index);
  std::vector<PathCorner> corners;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const Vec3 in = p[i] - p[i - 1];
    const Vec3 out = p[i + 1] - p[i];
    const double turn = std::acos(std::clamp(in.normalized().dot(out.normalized()), -1.0, 1.0));
    // Below a microradian the arc's centre lies too far out to be computed accurately, and the
    // arc would be indistinguishable from the vertex anyway.
    if (!(turn > std::max(min_turn, 1e-6))) continue;
    PathCorner c;
    c.vertex = index[i];
    c.point = p[i];
    c.turn = turn;
    c.in = in.normalized();
    c.out = out.normalized();
    c.radius_by_deviation = deviation / (1.0 - std::cos(0.5 * turn));
    c.radius_by_segments = 0.5 * std::min(in.norm(), out.norm()) / std::tan(0.5 * turn);
    c.radius = std::min(c.radius_by_deviation, c.radius_by_segments);
    corners.push_back(c);
  }
  return corners;
}

std::vector<Vec3> FilletCorners(const std::vector<Vec3>& points, const std::vector<PathCorner>& corners,
                                double spacing) {
  std::vector<Vec3> p;
  std::vector<int> index;
  DistinctPoints(points, p, index);
  std::vector<Vec3> out;
  std::size_t next = 0;  // next corner to place
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (next < corners.size() && corners[next].vertex == index[i] && i > 0 && i + 1 < p.size()) {
      const PathCorner& c = corners[next++];
      const Vec3 t1 = (p[i] - p[i - 1]).normalized();
      const Vec3 t2 = (p[i + 1] - p[i]).normalized();
      const double d = c.radius * std::tan(0.5 * c.turn);
      const Vec3 start = p[i] - d * t1;
      const Vec3 inward = (t2 - t1).normalized();
      const Vec3 centre = p[i] + inward * (c.radius / std::cos(0.5 * c.turn));
      const Vec3 u = (start - centre) / c.radius;
      const int pieces = std::max(2, static_cast<int>(std::ceil(c.radius * c.turn / spacing)));
      for (int k = 0; k <= pieces; ++k) {
        const double a = c.turn * k / pieces;
        out.push_back(centre + c.radius * (std::cos(a) * u + std::sin(a) * t1));
      }
    } else {
      out.push_back(p[i]);
    }
  }
  return out;
}

LosSetpoint PathLos(const Path3& path, const Vec3& p_0, const PathProjection& proj, double lookahead) {
  return LosToPoint(p_0, path.PointAt(proj.along + lookahead));
}

LosSetpoint PathTangentLos(const Path3& path, const Vec3& p_0, const PathProjection& proj, double lookahead,
                           double vertical_lookahead, double lead) {
  const Vec3 t = path.TangentAt(std::min(proj.along + std::max(lead, 0.0), path.length()));
  const double horizontal = std::hypot(t.x(), t.z());
  const Vec2 d = ToPlane(p_0) - ToPlane(proj.closest);
  LosSetpoint out;
  if (horizontal > 1e-9) {
    const double chi_p = Bearing(ToPlane(t));
    const double e = d.dot(LeftNormal(chi_p));
    out.heading = WrapPi(chi_p - std::atan(e / lookahead));
  } else {
    out.heading = LosToPoint(p_0, path.PointAt(proj.along + lookahead)).heading;
  }
  const double gamma_p = std::atan2(t.y(), horizontal);
  out.pitch = gamma_p - std::atan((p_0.y() - proj.closest.y()) / vertical_lookahead);
  return out;
}

double PathSpeedRef(const PathParams& p, const Vec3& tangent) {
  if (p.speed_mode == PathSpeedMode::kAlongPath) return std::min(p.speed, p.speed_max);
  const double tx = tangent.x();
  if (tx * p.speed_max <= p.speed) return p.speed_max;
  return p.speed / tx;
}

}  // namespace swan
