// The hull: 6-DoF rigid body with added mass, damping on the velocity relative to the water and
// metacentric restoring (math.md §2), and its three integrators.
#include <cmath>

#include "plant_internal.hpp"
#include "swan/plant/plant.hpp"

namespace swan {
namespace {

struct HullVec {  // integration vector (p, q as 4 numbers, v, ω)
  Vec3 p;
  Eigen::Vector4d q;  // (w, x, y, z); unit only up to the integration error inside a step
  Vec3 v;
  Vec3 w;
};

inline Quat ToQuat(const Eigen::Vector4d& q) { return Quat(q[0], q[1], q[2], q[3]); }

// The hull's right-hand side (math.md §2); the one implementation behind CalcHullDerivative and
// both integrators. `current` says whether current_0 is non-zero: without a current the relative
// velocity is the velocity and the M_A ν̇_c term vanishes, which saves a third of the work.
HullVec HullRate(const PlantModel& m, const HullVec& x, const Vec6& tau_ext, const Vec3& current_0, bool current) {
  const HullParams& h = m.hull();
  const Mat3 R_0b = ToQuat(x.q).toRotationMatrix();
  const Vec3& v = x.v;
  const Vec3& w = x.w;
  Vec3 v_c = Vec3::Zero();
  if (current) v_c = R_0b.transpose() * current_0;  // current in body axes
  const Vec3 v_r = v - v_c;

  // Coriolis–centripetal: rigid body on ν, added mass on ν_r (math.md §2, Fossen 2011 §10.3).
  Vec3 force = tau_ext.head<3>() - w.cross(h.mass * v);
  Vec3 moment = tau_ext.tail<3>() - w.cross((h.inertia + h.added_inertia).cwiseProduct(w));
  if (h.munk_moment) {
    const Vec3 p_a = h.added_mass.cwiseProduct(v_r);
    force -= w.cross(p_a);
    moment -= v_r.cross(p_a);
  }
  // M_A ν̇_c with ν̇_c = −ω × v_c for a current constant in {0}.
  if (current) force -= h.added_mass.cwiseProduct(w.cross(v_c));

  // Quadratic damping on the relative velocity; roll linear + quadratic.
  force -= Vec3(h.d2x * v_r.x() * std::abs(v_r.x()), h.d2y * v_r.y() * std::abs(v_r.y()),
                h.d2z * v_r.z() * std::abs(v_r.z()));
  moment -= Vec3(h.roll_damping_linear * w.x() + h.roll_damping_quadratic * w.x() * std::abs(w.x()),
                 h.rotational_damping_quadratic * w.y() * std::abs(w.y()),
                 h.rotational_damping_quadratic * w.z() * std::abs(w.z()));

  // Restoring: weight at G, buoyancy at r_B = (0, Y_c, 0); k_b = world up in {b}.
  const Vec3 k_b = R_0b.row(1).transpose();
  force += (m.buoyancy() - m.weight()) * k_b;
  moment += Vec3(0.0, h.metacentric_height, 0.0).cross(m.buoyancy() * k_b);

  const Vec6& m_inv = m.mass_inverse_diagonal();  // M is diagonal (plant_model.cpp)
  HullVec d;
  d.v = m_inv.head<3>().cwiseProduct(force);
  d.w = m_inv.tail<3>().cwiseProduct(moment);
  d.p = R_0b * v;
  const Eigen::Vector4d& q = x.q;  // q̇ = ½ q ⊗ (0, ω)
  d.q << -0.5 * (q[1] * w.x() + q[2] * w.y() + q[3] * w.z()), 0.5 * (q[0] * w.x() + q[2] * w.z() - q[3] * w.y()),
      0.5 * (q[0] * w.y() + q[3] * w.x() - q[1] * w.z()), 0.5 * (q[0] * w.z() + q[1] * w.y() - q[2] * w.x());
  return d;
}

inline HullVec Axpy(const HullVec& x, double a, const HullVec& d) {
  return {x.p + a * d.p, x.q + a * d.q, x.v + a * d.v, x.w + a * d.w};
}

inline HullVec ToHullVec(const Vec3& p, const Quat& q, const Vec3& v, const Vec3& w) {
  return {p, Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()), v, w};
}

}  // namespace

HullDerivative CalcHullDerivative(const PlantModel& m, const HullState& x, const Vec6& tau_ext, const Vec3& current_0) {
  const HullVec d = HullRate(m, ToHullVec(x.p_0G, x.q_0b, x.v_b, x.w_b), tau_ext, current_0, !current_0.isZero(0.0));
  HullDerivative out;
  out.p_dot = d.p;
  out.q_dot = d.q;
  out.nu_dot << d.v, d.w;
  return out;
}

double CalcHullKineticEnergy(const PlantModel& m, const Vec3& v_b, const Vec3& w_b) {
  Vec6 nu;
  nu << v_b, w_b;
  return 0.5 * nu.dot(m.mass_matrix() * nu);
}

namespace plant_internal {

void StepHull(const PlantModel& m, const Vec6& tau, const Vec3& current_0, PlantState& s) {
  const double dt = m.numerics().dt;
  const bool current = !current_0.isZero(0.0);
  const HullVec x = ToHullVec(s.p_0G, s.q_0b, s.v_b, s.w_b);
  if (m.numerics().hull_integrator == HullIntegrator::kRk4) {
    const HullVec k1 = HullRate(m, x, tau, current_0, current);
    const HullVec k2 = HullRate(m, Axpy(x, 0.5 * dt, k1), tau, current_0, current);
    const HullVec k3 = HullRate(m, Axpy(x, 0.5 * dt, k2), tau, current_0, current);
    const HullVec k4 = HullRate(m, Axpy(x, dt, k3), tau, current_0, current);
    const double h6 = dt / 6.0;
    s.p_0G = x.p + h6 * (k1.p + 2.0 * (k2.p + k3.p) + k4.p);
    s.q_0b = ToQuat(x.q + h6 * (k1.q + 2.0 * (k2.q + k3.q) + k4.q)).normalized();
    s.v_b = x.v + h6 * (k1.v + 2.0 * (k2.v + k3.v) + k4.v);
    s.w_b = x.w + h6 * (k1.w + 2.0 * (k2.w + k3.w) + k4.w);
  } else if (m.numerics().hull_integrator == HullIntegrator::kRk2) {
    // Explicit midpoint: the rate at the half step carries the whole step.
    const HullVec k1 = HullRate(m, x, tau, current_0, current);
    const HullVec k2 = HullRate(m, Axpy(x, 0.5 * dt, k1), tau, current_0, current);
    s.p_0G = x.p + dt * k2.p;
    s.q_0b = ToQuat(x.q + dt * k2.q).normalized();
    s.v_b = x.v + dt * k2.v;
    s.w_b = x.w + dt * k2.w;
  } else {
    // Semi-implicit Euler: velocities first, then pose with the new velocities.
    const HullVec k = HullRate(m, x, tau, current_0, current);
    s.v_b = x.v + dt * k.v;
    s.w_b = x.w + dt * k.w;
    const Vec3& w = s.w_b;
    const double angle = w.norm() * dt;
    const Quat dq = angle > 0.0 ? Quat(Eigen::AngleAxisd(angle, w / w.norm())) : Quat::Identity();
    s.q_0b = (s.q_0b * dq).normalized();
    s.p_0G = x.p + dt * (s.q_0b * s.v_b);
  }
}

}  // namespace plant_internal
}  // namespace swan
