#pragma once
/// Thrust wrench of the vectored propeller and the open-water propeller model (math.md §1.4, §4.1).
/// Pure, allocation-free functions; body axes {b}: x forward, y up, z starboard.
#include "swan/common/types.hpp"
#include "swan/wrist/wrist.hpp"

namespace swan {

/// Open-water propeller coefficients (math.md §4.1, §9). Plain values, no YAML block of its own.
struct PropellerCoefficients {
  double rho{1025.0};    ///< water density [kg/m³]
  double diameter{0.2};  ///< propeller diameter D [m]
  double k_t{0.15};      ///< thrust coefficient K_T [-]
  double k_q{0.015};     ///< torque coefficient K_Q [-]
};

/// Thrust force on the hull in body axes, F_b = T t_b (paper eq. 1) [N]. T > 0 pushes forward.
Vec3 ThrustForceBody(double thrust, const Deflection& d);

/// Moment about G of a force F_b applied at P, r_P = (−arm, 0, 0) in {b}: M_b = r_P × F_b [N·m].
/// With F_b = T t_b this is arm·T·(0, t_bz, −t_by), i.e. M_y = +l T cos δd sin δr and
/// M_z = −l T sin δd (math.md §1.4). arm = |PG| [m] (> 0: P aft of G).
Vec3 ThrustMomentBody(double thrust, const Deflection& d, double arm);

/// Same moment for an arbitrary force vector applied at P = (−arm, 0, 0) [N·m].
Vec3 MomentAboutG(const Vec3& F_b, double arm);

/// A thrust axis given in the roll-free frame turned into body axes by the hull's roll ϑ,
/// Rx(−ϑ)·t_free, from cos ϑ and sin ϑ (math.md §3.4, D2).
inline Vec3 RollFreeAxisToBody(const Vec3& t_free, double cos_roll, double sin_roll) {
  return {t_free.x(), cos_roll * t_free.y() + sin_roll * t_free.z(), -sin_roll * t_free.y() + cos_roll * t_free.z()};
}

/// Propeller thrust T = ρ D⁴ K_T n|n| [N], n in rev/s.
double PropellerThrust(const PropellerCoefficients& c, double n);

/// Propeller reaction torque Q = ρ D⁵ K_Q n|n| [N·m] (about the thrust axis, same sign as n|n|).
double PropellerTorque(const PropellerCoefficients& c, double n);

/// Propeller speed for a demanded thrust, n* = sgn(T*) sqrt(|T*| / (ρ D⁴ K_T)) [rev/s]; exact inverse
/// of PropellerThrust. Precondition: ρ, D, K_T > 0 (returns 0 otherwise).
double PropellerSpeedForThrust(const PropellerCoefficients& c, double thrust);

}  // namespace swan
