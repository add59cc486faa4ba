#include "swan/common/rotation.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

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
