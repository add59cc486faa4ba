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
  double mass{80.0};                   ///< m [kg]
  double metacentric_height{0.02};     ///< Y_c, centre of buoyancy above G [m]
  double thrust_arm{0.6};              ///< |PG|, thrust point aft of G [m]
  double d2x{25.0};                    ///< quadratic surge drag, X = −d2x u|u| [kg/m]
  double d2y{125.0};                   ///< quadratic cross-flow drag, Y = −d2y v|v| [kg/m]
  double delta_d_max{DegToRad(25.0)};  ///< δd,max used by the min-speed bound [rad]
  double water_density{1025.0};        ///< ρ [kg/m³]
  double prop_diameter{0.2};           ///< D [m]
  double prop_kt{0.15};                ///< K_T, thrust coefficient (T = ρ D⁴ K_T n|n|)
  double yaw_damping{8.6};             ///< k_r, quadratic yaw damping N = −k_r r|r| [N·m·s²]
  double surge_mass{85.3};             ///< m − X_u̇, mass with surge added mass [kg]
  double lateral_mass{150.7};          ///< m − Y_v̇ = m − Z_ẇ, mass with heave/sway added mass [kg]
  double yaw_inertia{14.8};            ///< J_yy − M_q̇, yaw inertia with added inertia [kg·m²]

  template <class V>
  void Visit(V& v) {
    v.Field("mass", mass,
            {.unit = "kg",
             .bounds = ranges::Mass(false),
             .doc = "vehicle mass assumed by the controller",
             .source = "paper"});
    v.Field("metacentric_height", metacentric_height,
            {.unit = "m",
             .bounds = Bounds{0.0, 1.0},
             .doc = "Y_c, height of the centre of buoyancy above G assumed by the controller",
             .source = "paper",
             .range_source = "as vehicle.metacentric_height (1 m is beyond any AUV), but not negative: the min-speed "
                             "bound assumes a restoring moment"});
    v.Field("thrust_arm", thrust_arm,
            {.unit = "m",
             .bounds = ranges::Size(false),
             .doc = "|PG|, distance of the thrust point aft of G assumed by the controller",
             .source = "math.md §9"});
    v.Field("d2x", d2x,
            {.unit = "kg/m",
             .bounds = {0.01, ranges::kMaxDrag},
             .doc = "quadratic surge drag coefficient used by the speed feed-forward and the min-speed bound",
             .source = "paper",
             .range_source =
                 "divided by in the speed feed-forward and the min-speed bound (math.md §7): at least 0.01 kg/m, ten "
                 "times below half rho C_d A of a 5 cm micro-AUV (about 0.1 kg/m); at most the drag range (1e5 kg/m)"});
    v.Field(
        "d2y", d2y,
        {.unit = "kg/m",
         .bounds = ranges::Drag(false),
         .doc =
             "quadratic cross-flow (heave/sway) drag coefficient used to predict the angle of attack of a steady climb",
         .source = "paper"});
    v.Angle("delta_d_max_deg", delta_d_max,
            {.unit = "deg",
             .bounds = {0, 90, true, true},
             .doc = "largest vertical deflection the min-speed bound may count on (before the guidance margin)",
             .source = "paper",
             .range_source = "a deflection below a right angle, beyond which the thrust would point sideways"});
    v.Field("water_density", water_density,
            {.unit = "kg/m^3",
             .bounds = ranges::Density(),
             .doc = "water density for the thrust-to-propeller-speed map",
             .source = "paper"});
    v.Field("prop_diameter", prop_diameter,
            {.unit = "m",
             .bounds = ranges::Size(false),
             .doc = "propeller diameter D for the thrust-to-propeller-speed map",
             .source = "paper"});
    v.Field("yaw_damping", yaw_damping,
            {.unit = "N*m*s^2",
             .bounds = ranges::Damping(false),
             .doc = "k_r, quadratic yaw damping N = -k_r r|r| assumed by the controller; sets the smallest turn radius "
                    "used to plan path corners",
             .source = "math.md §6.5 (the plant's rotational_damping_quadratic)"});
    v.Field("surge_mass", surge_mass,
            {.unit = "kg",
             .bounds = ranges::Mass(false),
             .doc = "mass plus surge added mass assumed by the station-keeping loop",
             .source = "paper mass + math.md §9 added mass"});
    v.Field("lateral_mass", lateral_mass,
            {.unit = "kg",
             .bounds = ranges::Mass(false),
             .doc = "mass plus heave (and sway) added mass assumed by the station-keeping loop",
             .source = "paper mass + math.md §9 added mass"});
    v.Field("yaw_inertia", yaw_inertia,
            {.unit = "kg*m^2",
             .bounds = ranges::Inertia(false),
             .doc = "yaw moment of inertia plus added inertia assumed by the station-keeping heading loop",
             .source = "paper inertia + math.md §9 added inertia"});
    v.Field(
        "prop_kt", prop_kt,
        {.unit = "",
         .bounds = {0.01, ranges::kMaxScrewCoefficient},
         .doc = "propeller thrust coefficient K_T for the thrust-to-propeller-speed map",
         .source = "math.md §9",
         .range_source = "divided by in the thrust-to-speed map n = sqrt(T / (rho D^4 K_T)): at least 0.01, ten times "
                         "below the open-water K_T0 of real screws (0.1 to 0.6); at most the screw-chart range (10)"});
  }
};

/// Restoring pitch moment per unit sin ψ, m g Y_c [N·m] (paper eq. 3).
inline double RestoringMomentScale(const VehicleModelParams& m) { return m.mass * kGravity * m.metacentric_height; }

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

/// The two equilibria of steady straight flight at speed V and flight-path angle γ (math.md §7.1):
/// the cross-flow drag d2y V² sin α|sin α| balances the transverse thrust whose moment holds the
/// pitch ψ = γ + α, |PG| d2y V² sin α|sin α| = m g Y_c sin(γ + α). In small angles, with
/// k = |PG| d2y V² and c = m g Y_c, k α|α| = c (γ + α). The low branch is the root that is 0 on a
/// level line, α_low = −sgn(γ)·(c − sqrt(c² − 4 k c |γ|))/(2k); it exists for
/// |γ| ≤ c/(4k) (LowBranchMaxClimb) and ends there at α = −sgn(γ)·c/(2k). The high branch (the
/// nose-up one for a climb) starts at |α| = c/k on a level line.   [rad]
/// Beyond the fold it returns the fold's α. V ≤ 0 or Y_c = 0: returns 0.
double LowBranchAngleOfAttack(const VehicleModelParams& m, double flight_path_angle, double speed);

/// Steepest |γ| of the low branch at speed V: c/(4k) = m g Y_c/(4 |PG| d2y V²), capped at π/2 [rad].
double LowBranchMaxClimb(const VehicleModelParams& m, double speed);

/// |α| of the level-flight high branch at speed V: c/k = m g Y_c/(|PG| d2y V²) [rad] (small angles).
double HighBranchLevelAngleOfAttack(const VehicleModelParams& m, double speed);

/// Steady level turn at rudder deflection δr, per unit surge speed u (math.md §6.5). Every force of
/// the model is quadratic in the velocities, so the turn scales with u: with yaw rate r, sway w
/// (outwards) and thrust T,
///   surge  T cos δr = d2x u² + m w r          (the centripetal coupling of the skidding hull)
///   sway   d2y w² = m u r + T sin δr           (cross-flow drag against centripetal force and the thrust's side push)
///   yaw    |PG| T sin δr = k_r r²              (thrust moment against the quadratic yaw damping)
/// The path radius V/r = sqrt(u² + w²)/r does not depend on u at a given δr; the thrust it needs is
/// T = thrust_per_speed2 · u².
struct SteadyTurn {
  double thrust_per_speed2{0.0};  ///< T/u² [kg/m]
  double rate_per_speed{0.0};     ///< r/u [1/m]
  double drift{0.0};              ///< w/u = tan β, β the drift angle [-]
  double radius{0.0};             ///< path radius [m]
};
SteadyTurn SteadyTurnAt(const VehicleModelParams& m, double delta_r);

/// Smallest path radius of a steady level turn flown at surge speed u with |δr| ≤ delta_max and
/// T ≤ thrust_max (math.md §6.5): the radius at delta_max while its thrust fits, otherwise at the
/// deflection whose thrust is thrust_max. It grows with u once the thrust limit binds [m].
double MinTurnRadius(const VehicleModelParams& m, double delta_max, double speed, double thrust_max);

/// Top speed in straight flight with the thrust axis deflected by δd: sqrt(T_max cos δd / d2x) [m/s].
double MaxSpeedAtThrust(const VehicleModelParams& m, double thrust_max, double delta_d);

}  // namespace swan
