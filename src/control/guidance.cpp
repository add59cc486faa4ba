#include "swan/control/guidance.hpp"

#include <cmath>

namespace swan {

// math.md §6.1 (corrected: atan2 for φ*, horizontal range for ψ*).
LosSetpoint LosToPoint(const Vec3& p_0, const Vec3& target_0) {
  const Vec2 d = ToPlane(target_0) - ToPlane(p_0);
  return {.heading = std::atan2(d.y(), d.x()), .pitch = std::atan2(target_0.y() - p_0.y(), d.norm())};
}

SegmentTrack TrackSegment(const Vec2& p, const Vec2& a, const Vec2& b, double lookahead) {
  const Vec2 ab = b - a;
  SegmentTrack t;
  t.length = ab.norm();
  t.course = Bearing(ab);
  const Vec2 ap = p - a;
  t.along = ap.dot(HeadingDir(t.course));
  t.cross_track = ap.dot(LeftNormal(t.course));
  t.heading_ref = WrapPi(t.course - std::atan(t.cross_track / lookahead));
  return t;
}

ArcTrack TrackArc(const Vec2& p, const Vec2& c, double r, int turn, double lookahead) {
  const Vec2 cp = p - c;
  ArcTrack t;
  t.angle = Bearing(cp);
  t.cross_track = turn * (r - cp.norm());
  const double chi = t.angle + turn * (kPi / 2);
  t.heading_ref = WrapPi(chi - std::atan(t.cross_track / lookahead));
  return t;
}

double TurnHysteresis::Apply(double e) {
  if (sign_ != 0 && std::abs(e) > kPi - band_ && (e > 0.0 ? 1 : -1) != sign_) {
    e += sign_ * kTwoPi;  // same target direction, reached by continuing the old turn
  }
  if (e != 0.0) sign_ = e > 0.0 ? 1 : -1;
  return e;
}

}  // namespace swan
