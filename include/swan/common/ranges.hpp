#pragma once
/// Physical ranges shared by many scenario keys. Every numeric key has a finite range, so no value
/// the loader accepts can overflow the model's arithmetic; a key with a range of its own (angles,
/// fractions, rates) states it at its declaration, every other key takes one of these. Each range
/// carries its basis (Bounds::basis), printed in the "range from" column of docs/scenario.md and
/// explained in its section "Where the ranges come from".
#include "swan/common/params.hpp"

namespace swan::ranges {

inline constexpr double kWorkspace = 1e5;     ///< [m] every point lies within ±kWorkspace on each axis
inline constexpr double kMaxSpeed = 50.0;     ///< [m/s] any speed of the vehicle or the water
inline constexpr double kMaxTime = 1e9;       ///< [s] any time, time constant or window (1e9 = never)
inline constexpr double kMaxMass = 1e6;       ///< [kg] masses and added masses
inline constexpr double kMaxInertia = 1e6;    ///< [kg·m²] moments of inertia
inline constexpr double kMaxDrag = 1e5;       ///< [kg/m] quadratic drag ½ ρ C_d A
inline constexpr double kMaxDamping = 1e6;    ///< [N·m·s, N·m·s²] rotational damping
inline constexpr double kMaxSize = 10.0;      ///< [m] a part of the vehicle
inline constexpr double kMaxScrewCoefficient = 10.0;  ///< K_T, K_Q and their slopes
inline constexpr double kMaxForce = 1e4;      ///< [N] thrust and force limits
inline constexpr double kMaxTorque = 1e3;     ///< [N·m] drive and friction torques
inline constexpr double kMaxGain = 1e6;       ///< controller gains, any unit
inline constexpr double kMaxDensity = 2000.0;  ///< [kg/m³] water density
inline constexpr double kMaxGravity = 100.0;  ///< [m/s²]
inline constexpr double kMaxElectric = 1e3;   ///< [V, A, Ω] drive voltages, currents, resistances
inline constexpr double kMaxMotorConstant = 10.0;  ///< [N·m/A, V·s/rad, H]
inline constexpr double kMaxShaftRate = 1e4;  ///< [rad/s, rev/s, rev/s²] shaft and joint rates
inline constexpr double kMaxGearRatio = 1e4;
inline constexpr double kMaxShaftInertia = 1.0;  ///< [kg·m²] rotor and duct inertias
inline constexpr double kMaxCriterionAngle = 180.0;  ///< [deg] angle criteria

namespace detail {
constexpr Bounds UpTo(double max, bool zero_allowed, std::string_view basis) {
  return {0.0, max, !zero_allowed, false, basis};
}
}  // namespace detail

/// A coordinate of a point in the world, or a signed length along an axis.
constexpr Bounds Coordinate() { return {-kWorkspace, kWorkspace, false, false, "workspace"}; }
/// A distance or length in the world (lookaheads, tolerances, radii).
constexpr Bounds Length(bool zero_allowed = false) { return detail::UpTo(kWorkspace, zero_allowed, "workspace"); }
constexpr Bounds Speed(bool zero_allowed = false) { return detail::UpTo(kMaxSpeed, zero_allowed, "speed"); }
constexpr Bounds Time(bool zero_allowed = true) { return detail::UpTo(kMaxTime, zero_allowed, "time"); }
constexpr Bounds Mass(bool zero_allowed = false) { return detail::UpTo(kMaxMass, zero_allowed, "mass"); }
constexpr Bounds Inertia(bool zero_allowed = false) { return detail::UpTo(kMaxInertia, zero_allowed, "mass"); }
constexpr Bounds Drag(bool zero_allowed = true) { return detail::UpTo(kMaxDrag, zero_allowed, "drag"); }
constexpr Bounds Damping(bool zero_allowed = true) { return detail::UpTo(kMaxDamping, zero_allowed, "drag"); }
constexpr Bounds Size(bool zero_allowed = false) { return detail::UpTo(kMaxSize, zero_allowed, "size"); }
constexpr Bounds ScrewCoefficient(bool zero_allowed = true) {
  return detail::UpTo(kMaxScrewCoefficient, zero_allowed, "screw charts");
}
constexpr Bounds Force(bool zero_allowed = true) { return detail::UpTo(kMaxForce, zero_allowed, "force"); }
constexpr Bounds Torque(bool zero_allowed = true) { return detail::UpTo(kMaxTorque, zero_allowed, "drive"); }
constexpr Bounds Gain(bool zero_allowed = true) { return detail::UpTo(kMaxGain, zero_allowed, "gain"); }
constexpr Bounds SignedGain() { return {-kMaxGain, kMaxGain, false, false, "gain"}; }
constexpr Bounds Density() { return detail::UpTo(kMaxDensity, false, "density"); }
constexpr Bounds Gravity() { return detail::UpTo(kMaxGravity, false, "gravity"); }
constexpr Bounds Electric(bool zero_allowed = false) { return detail::UpTo(kMaxElectric, zero_allowed, "drive"); }
constexpr Bounds MotorConstant(bool zero_allowed = false) {
  return detail::UpTo(kMaxMotorConstant, zero_allowed, "drive");
}
constexpr Bounds ShaftRate(bool zero_allowed = false) { return detail::UpTo(kMaxShaftRate, zero_allowed, "drive"); }
constexpr Bounds GearRatio() { return detail::UpTo(kMaxGearRatio, false, "drive"); }
constexpr Bounds ShaftInertia(bool zero_allowed = false) {
  return detail::UpTo(kMaxShaftInertia, zero_allowed, "drive");
}
constexpr Bounds CriterionAngle() { return detail::UpTo(kMaxCriterionAngle, true, "angle"); }

}  // namespace swan::ranges
