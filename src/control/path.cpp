#include "swan/control/path.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace swan {

PlanStatus Path3::Assemble(const std::vector<Vec3>& points, const std::vector<int>& source,
                           Path3& out) {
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
    dense.push_back(h.axis == HelixAxis::kVertical ? h.centre + Vec3(c, climb, -s)
                                                   : h.centre + Vec3(climb, c, -s));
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

LosSetpoint PathLos(const Path3& path, const Vec3& p_0, const PathProjection& proj, double lookahead) {
  return LosToPoint(p_0, path.PointAt(proj.along + lookahead));
}

LosSetpoint PathTangentLos(const Path3& path, const Vec3& p_0, const PathProjection& proj,
                           double lookahead, double vertical_lookahead, double lead) {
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
