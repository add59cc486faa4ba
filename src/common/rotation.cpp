#include "swan/common/rotation.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "swan/common/angles.hpp"

namespace swan {

Mat3 Rx(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 R;
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  return R;
}

Mat3 Ry(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 R;
  R << c, 0, s, 0, 1, 0, -s, 0, c;
  return R;
}

Mat3 Rz(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Mat3 R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

Mat3 Skew(const Vec3& v) {
  Mat3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

Mat3 ExpSo3(const Vec3& v) {
  const double th2 = v.squaredNorm();
  const Mat3 K = Skew(v);
  double a, b;  // R = I + a K + b K²
  if (th2 < 1e-12) {
    a = 1.0 - th2 / 6.0;
    b = 0.5 - th2 / 24.0;
  } else {
    const double th = std::sqrt(th2);
    a = std::sin(th) / th;
    b = (1.0 - std::cos(th)) / th2;
  }
  return Mat3::Identity() + a * K + b * K * K;
}

Mat3 RotationFromEuler(const EulerAngles& e) { return Ry(e.heading) * Rz(e.pitch) * Rx(e.roll); }

EulerAngles EulerFromRotation(const Mat3& R) {
  // First column is the body x axis: (cφ cψ, sψ, −sφ cψ).
  EulerAngles e;
  const double s_pitch = std::clamp(R(1, 0), -1.0, 1.0);
  e.pitch = std::asin(s_pitch);
  // cos ψ below 1e-12, tested on its square (no hypot: the entries are bounded by 1).
  if (R(0, 0) * R(0, 0) + R(2, 0) * R(2, 0) < 1e-24) {
    // Gimbal lock: only heading ± roll is defined; put it all in heading.
    e.roll = 0.0;
    e.heading = std::atan2(R(0, 2), R(2, 2));
    return e;
  }
  e.heading = std::atan2(-R(2, 0), R(0, 0));
  // Row 1 holds (sψ, cψ cϑ, −cψ sϑ).
  e.roll = std::atan2(-R(1, 2), R(1, 1));
  return e;
}

EulerAngles EulerFromRotation(const Mat3& R, EulerCarry& carry) {
  // The pairs of EulerFromRotation: heading (R00, −R20), pitch (hypot(R00, R20), R10), roll
  // (R11, −R12); the first and last are scaled by cos ψ, which the angle between pairs ignores.
  const double hx = R(0, 0), hy = -R(2, 0), rx = R(1, 1), ry = -R(1, 2);
  const double py = R(1, 0), px = std::sqrt(hx * hx + hy * hy);
  double dh = 0.0, dp = 0.0, dr = 0.0;
  const bool carried = carry.CanCarry() && px > 0.1 && SmallTurn(carry.heading_x, carry.heading_y, hx, hy, &dh) &&
                       SmallTurn(carry.pitch_x, carry.pitch_y, px, py, &dp) &&
                       SmallTurn(carry.roll_x, carry.roll_y, rx, ry, &dr);
  if (carried) {
    carry.e.heading = WrapPi(carry.e.heading + dh);
    carry.e.pitch += dp;
    carry.e.roll = WrapPi(carry.e.roll + dr);
  } else {
    carry.e = EulerFromRotation(R);
  }
  carry.Close(carried, px > 0.1);  // away from gimbal lock the pairs define the angles
  carry.heading_x = hx, carry.heading_y = hy;
  carry.pitch_x = px, carry.pitch_y = py;
  carry.roll_x = rx, carry.roll_y = ry;
  return carry.e;
}

Mat3 Orthonormalize(const Mat3& R) {
  Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 Q = svd.matrixU() * svd.matrixV().transpose();
  if (Q.determinant() < 0.0) {
    Mat3 U = svd.matrixU();
    U.col(2) *= -1.0;
    Q = U * svd.matrixV().transpose();
  }
  return Q;
}

}  // namespace swan
