#pragma once
/// Elementary rotations and the attitude convention of docs/conventions.md (math.md §1.3):
/// R_0b = Ry(heading) · Rz(pitch) · Rx(roll), world Y up, body x forward, y up, z starboard.
#include "swan/common/angles.hpp"
#include "swan/common/types.hpp"

namespace swan {

Mat3 Rx(double a);
Mat3 Ry(double a);
Mat3 Rz(double a);

/// Skew-symmetric matrix [v]× with [v]× w = v × w.
Mat3 Skew(const Vec3& v);

/// Rotation exp([v]×) (Rodrigues), exact for any |v|, well-behaved near 0.
Mat3 ExpSo3(const Vec3& v);

/// Heading φ, pitch ψ, roll ϑ [rad] (paper's "rate", "trim" and roll angles).
struct EulerAngles {
  double heading{0.0};
  double pitch{0.0};
  double roll{0.0};
};

/// R_0b from heading, pitch and roll (intrinsic Y–Z–X).
Mat3 RotationFromEuler(const EulerAngles& e);
/// Inverse of RotationFromEuler; pitch in [−π/2, π/2]. At |pitch| = π/2 the roll is set to 0.
EulerAngles EulerFromRotation(const Mat3& R_0b);

/// What a fixed-rate caller of EulerFromRotation may keep from one call to the next: the angles
/// and the (cos, sin) pairs they came from, unnormalised. With it, each angle moves by the small
/// angle between its previous and current pair (AtanSmall) instead of an atan2 or asin; the direct
/// extraction runs again after kCarryRefresh carried calls, after an increment above kSmallAngle,
/// and within 0.1 rad of gimbal lock (CarriedAngle). The angles agree with EulerFromRotation to a
/// few ulps.
struct EulerCarry : CarriedAngle {
  EulerAngles e{};
  double heading_x{1.0}, heading_y{0.0}, pitch_x{1.0}, pitch_y{0.0}, roll_x{1.0}, roll_y{0.0};
};
EulerAngles EulerFromRotation(const Mat3& R_0b, EulerCarry& carry);

/// Projects a nearly orthonormal matrix back onto SO(3) (SVD polar factor).
Mat3 Orthonormalize(const Mat3& R);

}  // namespace swan
