#pragma once
/// The controller's own vehicle estimates and the minimum-forward-speed bound for holding a pitch
/// angle against the metacentric restoring moment (paper §6.2, math.md §7).
///
/// The controller never reads the plant's parameters: everything it assumes about the vehicle
/// lives in VehicleModelParams (YAML block `controller.vehicle_model`), with the paper's values as
/// defaults. A mismatch between these estimates and the simulated plant is a legitimate
/// robustness experiment.
#include "swan/common/angles.hpp"
#include "swan/common/params.hpp"
#include "swan/common/ranges.hpp"
#include "swan/common/types.hpp"

namespace swan {

/// What the guidance and speed loops assume about the vehicle (YAML `controller.vehicle_model`).
struct VehicleModelParams {
  double mass{80.0};                     ///< m [kg]
  double metacentric_height{0.02};       ///< Y_c, centre of buoyancy above G [m]
  double thrust_arm{0.6};                ///< |PG|, thrust point aft of G [m]
  double d2x{25.0};                      ///< quadratic surge drag, X = −d2x u|u| [kg/m]
  double d2y{125.0};                     ///< quadratic cross-flow drag, Y = −d2y v|v| [kg/m]
  double delta_d_max{DegToRad(25.0)};    ///< δd,max used by the min-speed bound [rad]
  double water_density{1025.0};          ///< ρ [kg/m³]
  double prop_diameter{0.2};             ///< D [m]
  double prop_kt{0.15};                  ///< K_T, thrust coefficient (T = ρ D⁴ K_T n|n|)
  double surge_mass{85.3};               ///< m − X_u̇, mass with surge added mass [kg]
  double lateral_mass{150.7};            ///< m − Y_v̇ = m − Z_ẇ, mass with heave/sway added mass [kg]
  double yaw_inertia{14.8};              ///< J_yy − M_q̇, yaw inertia with added inertia [kg·m²]

  template <class V>
  void Visit(V& v) {
    v.Field("mass", mass, {.unit = "kg", .bounds = ranges::Mass(false), .doc = "vehicle mass assumed by the controller", .source = "paper"});
    v.Field("metacentric_height", metacentric_height, {.unit = "m", .bounds = Bounds{0.0, 1.0}, .doc = "Y_c, height of the centre of buoyancy above G assumed by the controller", .source = "paper"});
    v.Field("thrust_arm", thrust_arm, {.unit = "m", .bounds = ranges::Size(false), .doc = "|PG|, distance of the thrust point aft of G assumed by the controller", .source = "math.md §9"});
    v.Field("d2x", d2x, {.unit = "kg/m", .bounds = ranges::Drag(false), .doc = "quadratic surge drag coefficient used by the speed feed-forward and the min-speed bound", .source = "paper"});
    v.Field("d2y", d2y, {.unit = "kg/m", .bounds = ranges::Drag(false), .doc = "quadratic cross-flow (heave/sway) drag coefficient used to predict the angle of attack of a steady climb", .source = "paper"});
    v.Angle("delta_d_max_deg", delta_d_max, {.unit = "deg", .bounds = {0, 90, true, true}, .doc = "largest vertical deflection the min-speed bound may count on (before the guidance margin)", .source = "paper"});
    v.Field("water_density", water_density, {.unit = "kg/m^3", .bounds = ranges::Density(), .doc = "water density for the thrust-to-propeller-speed map", .source = "paper"});
    v.Field("prop_diameter", prop_diameter, {.unit = "m", .bounds = ranges::Size(false), .doc = "propeller diameter D for the thrust-to-propeller-speed map", .source = "paper"});
    v.Field("surge_mass", surge_mass, {.unit = "kg", .bounds = ranges::Mass(false), .doc = "mass plus surge added mass assumed by the station-keeping loop", .source = "paper mass + math.md §9 added mass"});
    v.Field("lateral_mass", lateral_mass, {.unit = "kg", .bounds = ranges::Mass(false), .doc = "mass plus heave (and sway) added mass assumed by the station-keeping loop", .source = "paper mass + math.md §9 added mass"});
    v.Field("yaw_inertia", yaw_inertia, {.unit = "kg*m^2", .bounds = ranges::Inertia(false), .doc = "yaw moment of inertia plus added inertia assumed by the station-keeping heading loop", .source = "paper inertia + math.md §9 added inertia"});
    v.Field("prop_kt", prop_kt, {.unit = "", .bounds = ranges::ScrewCoefficient(false), .doc = "propeller thrust coefficient K_T for the thrust-to-propeller-speed map", .source = "math.md §9"});
  }
};

/// Restoring pitch moment per unit sin ψ, m g Y_c [N·m] (paper eq. 3).
inline double RestoringMomentScale(const VehicleModelParams& m) {
  return m.mass * kGravity * m.metacentric_height;
}

/// Smallest forward speed at which the thrust's vertical component, limited by δd ≤ delta_d_max,
/// can hold pitch ψ against the restoring moment (math.md §7):
///   v_x,min = sqrt(m g Y_c |sin ψ| / (|PG| d2x tan δd,max))   [m/s]
double MinForwardSpeed(const VehicleModelParams& m, double pitch, double delta_d_max);

/// Largest |pitch| holdable at forward speed v (math.md §7):
///   ψ_max(v) = asin(min(1, |PG| d2x v² tan δd,max / (m g Y_c)))   [rad]
/// Returns π/2 when the vehicle has no restoring moment (Y_c = 0).
double MaxPitchAtSpeed(const VehicleModelParams& m, double speed, double delta_d_max);

/// Angle of attack of steady straight flight with the thrust axis deflected by |δd| (math.md §7,
/// docs/guidance.md §6): thrust balances the drag, so tan|δd| = (d2y/d2x) tan²α and
///   α = atan(sqrt(tan|δd| · d2x / d2y))   [rad]
/// The nose then points α above (climbing) or below (diving) the flight path.
double SteadyAngleOfAttack(const VehicleModelParams& m, double delta_d);

/// Smallest surge speed u at which a steady climb or dive at flight-path angle γ is possible
/// with |δd| ≤ delta_d_max: the pitch is |γ| + α(delta_d_max) and u must reach v_x,min of that
/// pitch (paper's bound with u = surge speed)   [m/s]
double MinClimbSpeed(const VehicleModelParams& m, double flight_path_angle, double delta_d_max);

/// Largest |flight-path angle| of a steady climb at surge speed u with |δd| ≤ delta_d_max:
/// ψ_max(u) − α(delta_d_max), not below 0   [rad]
double MaxClimbAngle(const VehicleModelParams& m, double speed, double delta_d_max);

/// Top speed in straight flight with the thrust axis deflected by δd: sqrt(T_max cos δd / d2x) [m/s].
double MaxSpeedAtThrust(const VehicleModelParams& m, double thrust_max, double delta_d);

}  // namespace swan
