// What the moving frame of the wrist (platform, duct, fins) asks of the drives and gives back to
// the hull: the loads at the joints and the mean reaction over a step (math.md §3.5, §4.2).
#include <cmath>

#include "plant_internal.hpp"
#include "swan/plant/plant.hpp"

namespace swan {
namespace {

/// I_s x with the axisymmetric I_s = I_t 1 + (I_a − I_t) t tᵀ of the moving frame, in {s}.
inline Vec3 FrameInertiaTimes(const DuctParams& d, const Vec3& t_s, const Vec3& x) {
  return d.inertia_transverse * x + (d.inertia_axial - d.inertia_transverse) * t_s.dot(x) * t_s;
}

/// Angular momentum about O of the moving frame, in {s}: I_s ω_s with ω_s = J⁻¹ θ̇.
inline Vec3 FrameMomentum(const DuctParams& d, const Mat3& J_inv, const Vec3& t_s, const Vec3& theta_rate) {
  return FrameInertiaTimes(d, t_s, J_inv * theta_rate);
}

}  // namespace

WristLoads CalcWristLoads(const PlantModel& m, const Mat3& R_sp, const Mat3& J_inv, const Vec3& theta_rate,
                          const Vec3& theta_accel) {
  const DuctParams& d = m.duct();
  WristLoads L;
  const Vec3 t_s = R_sp.col(2);
  L.omega_s = J_inv * theta_rate;
  const Vec3 omega_dot = J_inv * theta_accel;
  L.duct_rate = t_s.dot(L.omega_s);
  L.duct_torque = -d.k_d * L.duct_rate * std::abs(L.duct_rate);  // math.md §4.2
  const Vec3 Iw = FrameInertiaTimes(d, t_s, L.omega_s);
  const Vec3 Iwd = FrameInertiaTimes(d, t_s, omega_dot);
  L.moment_s = Iwd + L.omega_s.cross(Iw) - L.duct_torque * t_s;
  L.joint_torque = J_inv.transpose() * L.moment_s;  // τ = J⁻ᵀ m, math.md §3.5
  L.shaft_torque = L.joint_torque / (m.drives().gear_ratio * m.drives().gear_efficiency);
  return L;
}

namespace plant_internal {

Vec3 MeanWristReaction(const PlantModel& m, const WristPoseAt& start, const WristPoseAt& end, double duct_torque_mean) {
  // The water torque on the duct (mean of the sub-steps) and the rate of change of the moving
  // frame's angular momentum H = I_s J⁻¹ θ̇ between the poses at the step's start and end. The
  // momentum balance carries the inertial and gyroscopic terms and the change of J⁻¹ along the
  // step, which a sum of I_s J⁻¹ θ̈ misses.
  const DuctParams& d = m.duct();
  return (FrameMomentum(d, end.J_inv, end.t_s, end.theta_rate) -
          FrameMomentum(d, start.J_inv, start.t_s, start.theta_rate)) /
             m.numerics().dt -
         duct_torque_mean * start.t_s;
}

}  // namespace plant_internal
}  // namespace swan
