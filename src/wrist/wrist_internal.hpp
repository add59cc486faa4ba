#pragma once
// Internal building blocks of swan::wrist shared by the model, IK, FK and statics sources.
// Not installed; everything here is inline and allocation-free.
#include <cmath>

#include "swan/wrist/wrist.hpp"

namespace swan::wrist_internal {

/// Closed-form tilt Rz(a) Ry(ε) Rz(−a) = cos ε I + sin ε [k]× + (1 − cos ε) k kᵀ with the
/// horizontal axis k = (−sin a, cos a, 0) (math.md §3.2).
inline Mat3 TiltMatrix(double c_a, double s_a, double c_e, double s_e) {
  const double one_c = 1.0 - c_e;
  Mat3 R;
  R << c_e + one_c * s_a * s_a, -one_c * s_a * c_a, s_e * c_a,  //
      -one_c * s_a * c_a, c_e + one_c * c_a * c_a, s_e * s_a,   //
      -s_e * c_a, -s_e * s_a, c_e;
  return R;
}

/// Platform joint axes v_i = R v_i⁰; v_i⁰ lies in the platform plane, so only two columns count.
inline Vec3 LegAxis(const WristModel& m, int i, const Mat3& R) {
  const Vec3& v0 = m.v0()[static_cast<std::size_t>(i)];
  return R.col(0) * v0.x() + R.col(1) * v0.y();
}

/// Per-leg IK of one orientation without any trigonometric call except the final atan2
/// (math.md §3.3): A cos θ + B sin θ + C = 0, θ = atan2(B, A) + s·acos(−C/ρ), evaluated as
/// cos θ, sin θ from the angle-sum formulas.
struct LegIk {
  Vec3 cos_theta{Vec3::Zero()};
  Vec3 sin_theta{Vec3::Zero()};
  std::array<Vec3, 3> v{};  ///< v_i in {s}
  double z1{0.0};           ///< min_i |B_ii| / sin α1 (serial index)
  double z2{0.0};           ///< |det of normalised rows of A| (parallel index)
  bool reachable{false};
};

inline void SolveLegs(const WristModel& m, const Mat3& R, LegIk& out) {
  const double s1 = m.sin_a1(), c1 = m.cos_a1(), c2 = m.cos_a2();
  const double s = static_cast<double>(m.params().branch);
  double z1_sq = INFINITY;
  out.reachable = true;
  Vec3 a_rows[3];
  for (int i = 0; i < 3; ++i) {
    const Vec3 v = LegAxis(m, i, R);
    out.v[static_cast<std::size_t>(i)] = v;
    const double A = s1 * v.x(), B = s1 * v.y(), C = c1 * v.z() - c2;
    const double rho_sq = A * A + B * B;
    const double disc = rho_sq - C * C;  // ρ² sin² γ
    if (!(rho_sq > 0.0) || !(disc >= 0.0)) {
      out.reachable = false;
      return;
    }
    const double root = std::sqrt(disc);  // ρ sin γ
    // cos(φ + sγ), sin(φ + sγ) with cos φ = A/ρ, sin φ = B/ρ, cos γ = −C/ρ, sin γ = root/ρ.
    const double inv = 1.0 / rho_sq;
    const double ct = (-A * C - s * B * root) * inv;
    const double st = (-B * C + s * A * root) * inv;
    out.cos_theta[i] = ct;
    out.sin_theta[i] = st;
    z1_sq = std::fmin(z1_sq, disc);
    const Vec3 w(s1 * ct, s1 * st, c1);
    a_rows[i] = w.cross(v);
  }
  out.z1 = std::sqrt(z1_sq) / s1;  // |B_ii| = ρ_i |sin γ_i|
  const double det = a_rows[0].dot(a_rows[1].cross(a_rows[2]));
  const double norms = a_rows[0].squaredNorm() * a_rows[1].squaredNorm() * a_rows[2].squaredNorm();
  out.z2 = norms > 0.0 ? std::fabs(det) / std::sqrt(norms) : 0.0;
}

/// The IK acceptance of the singularity policy: reachable and both cheap indices above the floor.
inline bool PolicyOk(const LegIk& leg) { return leg.reachable && leg.z1 >= kWristMinIndex && leg.z2 >= kWristMinIndex; }

/// Only the reachability margin min_i (ρ_i² − C_i²) (negative: some leg cannot close).
inline double ReachMargin(const WristModel& m, const Mat3& R) {
  const double s1 = m.sin_a1(), c1 = m.cos_a1(), c2 = m.cos_a2();
  double margin = INFINITY;
  for (int i = 0; i < 3; ++i) {
    const Vec3 v = LegAxis(m, i, R);
    const double A = s1 * v.x(), B = s1 * v.y(), C = c1 * v.z() - c2;
    margin = std::fmin(margin, A * A + B * B - C * C);
  }
  return margin;
}

/// J = B⁻¹A from the proximal axes w_i and the platform orientation: row i of A is w_i × v_i,
/// B_ii = (e_z × w_i)·v_i (math.md §3.5). No trigonometry.
inline Mat3 JacobianFromAxes(const WristModel& m, const std::array<Vec3, 3>& w, const Mat3& R) {
  Mat3 J;
  for (int i = 0; i < 3; ++i) {
    const Vec3& wi = w[static_cast<std::size_t>(i)];
    const Vec3 v = LegAxis(m, i, R);
    J.row(i) = wi.cross(v).transpose() / (wi.x() * v.y() - wi.y() * v.x());
  }
  return J;
}

/// 1/κ₂ of J = B⁻¹A from the eigenvalues of JᵀJ (closed-form 3×3 solver).
double InverseCondition(const Mat3& J);

}  // namespace swan::wrist_internal
