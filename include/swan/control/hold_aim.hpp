#pragma once
/// The heading of the free-heading hold in a current (math.md §6.7, docs/guidance.md §12.8).
/// At rest a single thruster pushes only along the hull, and the hull's own drag is far from
/// isotropic (cross-flow drag d2y five times the axial d2x): turned by β against a current c, the
/// flow across it pushes the vehicle sideways with d2y c² sin²β, like a kite, while the thrust's
/// sideways part and the axial drag's cancel to first order. The aim is therefore the heading at
/// which thrust along the hull and the hull's drag model together give the force wanted.
#include "swan/common/types.hpp"

namespace swan {

/// The thrust along the hull of heading ψ (axis u) that, with the hull's axial drag for the flow
/// through the water w (world axes, the Y0 component ignored), gives f's axial part:
/// T = f·u + d2x (w·u)|w·u|.
double HullAxialThrust(double heading, const Vec3& f, const Vec3& w, double d2x);

/// The heading at which thrust along the hull and the hull's drag give the horizontal force f
/// (world axes): the root of f·n + d2y (w·n)·√((w·n)² + w_s²) = 0 nearest to `guess` within ±90°,
/// turned by π when the thrust T of HullAxialThrust would be negative there (the heading is that
/// of the thrust's push; the caller chooses which end of the hull points along it). The softening
/// w_s > 0 makes the law linear near β = 0 (the exact law, w_s = 0, has β ∝ √f⊥ there, an infinite
/// gain for small forces). With no root within ±90°, `guess` is taken as the root (and turned the same way).
double HullDragAim(const Vec3& f, const Vec3& w, double d2x, double d2y, double softening, double guess);

}  // namespace swan
