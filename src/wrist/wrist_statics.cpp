// Differential kinematics, statics and singularity measures (math.md §3.5, §3.6).
#include <algorithm>
#include <cmath>

#include "swan/wrist/wrist.hpp"
#include "wrist/wrist_internal.hpp"

namespace swan {
namespace {

using wrist_internal::LegAxis;

// Rows of A (w_i × v_i) and the diagonal of B ((u × w_i)·v_i, u = e_z).
struct LegMatrices {
  Vec3 a[3];
  Vec3 b_diag;
};

LegMatrices Legs(const WristModel& m, const Vec3& theta, const Mat3& R) {
  LegMatrices L;
  for (int i = 0; i < 3; ++i) {
    const Vec3 w = ProximalAxis(m, theta[i]);
    const Vec3 v = LegAxis(m, i, R);
    L.a[i] = w.cross(v);
    L.b_diag[i] = w.x() * v.y() - w.y() * v.x();
  }
  return L;
}

}  // namespace

Mat3 CalcJacobian(const WristModel& m, const Vec3& theta, const Mat3& R_sp) {
  const std::array<Vec3, 3> w{ProximalAxis(m, theta[0]), ProximalAxis(m, theta[1]), ProximalAxis(m, theta[2])};
  return wrist_internal::JacobianFromAxes(m, w, R_sp);
}

Vec3 CalcJointTorques(const WristModel& m, const Vec3& theta, const Mat3& R_sp, const Vec3& m_s) {
  // τ = J⁻ᵀ m = B A⁻ᵀ m; A⁻¹ has the columns c_i = (a2 × a3, a3 × a1, a1 × a2)/det A, so
  // (A⁻ᵀ m)_i = c_i · m / det A.
  const LegMatrices L = Legs(m, theta, R_sp);
  const Vec3 c0 = L.a[1].cross(L.a[2]), c1 = L.a[2].cross(L.a[0]), c2 = L.a[0].cross(L.a[1]);
  const double det = L.a[0].dot(c0);
  return Vec3(L.b_diag[0] * c0.dot(m_s), L.b_diag[1] * c1.dot(m_s), L.b_diag[2] * c2.dot(m_s)) / det;
}

SingularityMeasures CalcSingularity(const WristModel& m, const Vec3& theta, const Mat3& R_sp) {
  const LegMatrices L = Legs(m, theta, R_sp);
  SingularityMeasures s;
  const double min_b = L.b_diag.cwiseAbs().minCoeff();
  s.serial = min_b / m.sin_a1();
  const double norms = L.a[0].squaredNorm() * L.a[1].squaredNorm() * L.a[2].squaredNorm();
  const double det = L.a[0].dot(L.a[1].cross(L.a[2]));
  s.parallel = norms > 0.0 ? std::fabs(det) / std::sqrt(norms) : 0.0;
  if (!(min_b > 1e-12) || !std::isfinite(min_b)) {
    s.inv_cond = 0.0;  // serial singularity: J unbounded
    return s;
  }
  Mat3 J;
  for (int i = 0; i < 3; ++i) J.row(i) = L.a[i].transpose() / L.b_diag[i];
  s.inv_cond = wrist_internal::InverseCondition(J);
  return s;
}

bool IsReachable(const WristModel& m, const Mat3& R_sp) {
  const double s1 = m.sin_a1(), c1 = m.cos_a1(), c2 = m.cos_a2();
  for (int i = 0; i < 3; ++i) {
    const Vec3 v = LegAxis(m, i, R_sp);
    const double A = s1 * v.x(), B = s1 * v.y(), C = c1 * v.z() - c2;
    const double rho_sq = A * A + B * B;
    if (!(rho_sq > 0.0) || !(C * C <= rho_sq)) return false;
  }
  return true;
}

}  // namespace swan
