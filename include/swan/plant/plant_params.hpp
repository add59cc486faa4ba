#pragma once
/// User-facing parameters of the simulated vehicle (the "plant"): hull, propeller, finned duct,
/// wrist drives (swan/plant/drive_params.hpp), environment and plant numerics. Plain structs with defaults; each
/// declares its YAML keys through Visit() (swan/common/params.hpp). Values are SI inside (angles in radians). Defaults
/// and their sources: math.md §9 and docs/plant.md.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "swan/common/params.hpp"
#include "swan/common/ranges.hpp"
#include "swan/common/types.hpp"
#include "swan/plant/drive_params.hpp"

namespace swan {

/// Hull rigid body, added mass, damping and restoring (YAML block `vehicle`). math.md §2, §9.
/// Body frame {b}: origin at G, x forward, y up, z starboard.
struct HullParams {
  double mass{80.0};                         ///< m [kg]
  Vec3 inertia{2.0, 10.0, 10.0};             ///< (J_xx, J_yy, J_zz) about G in {b} [kg·m²]
  double d2x{25.0};                          ///< surge quadratic damping [kg/m]
  double d2y{125.0};                         ///< heave (y_b) quadratic damping [kg/m]
  double d2z{125.0};                         ///< sway (z_b) quadratic damping [kg/m]
  Vec3 added_mass{5.3, 70.7, 70.7};          ///< (−X_u̇, −Y_v̇, −Z_ẇ) magnitudes [kg]
  Vec3 added_inertia{0.1, 4.8, 4.8};         ///< (−K_ṗ, −M_q̇, −N_ṙ) magnitudes [kg·m²]
  double roll_damping_linear{0.5};           ///< K = −k1 p − k2 p|p|: k1 [N·m·s]
  double roll_damping_quadratic{0.2};        ///< k2 [N·m·s²]
  double rotational_damping_quadratic{8.6};  ///< M = −k q|q|, N = −k r|r| [N·m·s²]
  double metacentric_height{0.02};           ///< Y_c: centre of buoyancy above G along y_b [m]
  double thrust_arm{0.6};                    ///< |PG|: wrist centre P = (−|PG|, 0, 0) in {b} [m]
  double buoyancy_ratio{1.0};                ///< B / W, W = m g (1 = neutral) [-]
  bool munk_moment{false};                   ///< include the translational added-mass Coriolis (Munk) terms

  template <class V>
  void Visit(V& v) {
    v.Field("mass", mass,
            {.unit = "kg",
             .bounds = {0.0, 1e6, true, false},
             .doc = "total mass m (rigid body, without added mass)",
             .source = "paper",
             .range_source = "from a hand-launched AUV of a few kg (the paper's weighs 80 kg) up to 1000 t, a large "
                             "submarine; positive because the hull equations divide by it"});
    v.Field(
        "inertia", inertia,
        {.unit = "kg*m^2",
         .bounds = {0.0, 1e6, true, false},
         .doc = "principal moments (J_xx, J_yy, J_zz) about G in body axes",
         .source = "paper",
         .range_source =
             "the same bound as the mass: 1e6 kg·m² is a 1000 t hull with a 1 m radius of gyration or a 10 t hull with "
             "10 m (the paper's largest moment is 10 kg·m²); positive because the hull equations divide by it"});
    v.Field("d2x", d2x,
            {.unit = "kg/m",
             .bounds = ranges::Drag(true),
             .doc = "surge quadratic damping X = -d2x u_r|u_r|",
             .source = "paper"});
    v.Field("d2y", d2y,
            {.unit = "kg/m",
             .bounds = ranges::Drag(true),
             .doc = "quadratic damping along y_b (up) Y = -d2y v_r|v_r|",
             .source = "paper"});
    v.Field("d2z", d2z,
            {.unit = "kg/m",
             .bounds = ranges::Drag(true),
             .doc = "quadratic damping along z_b (starboard) Z = -d2z w_r|w_r|",
             .source = "paper"});
    v.Field("added_mass", added_mass,
            {.unit = "kg",
             .bounds = ranges::Mass(true),
             .doc = "added-mass magnitudes (-X_udot, -Y_vdot, -Z_wdot)",
             .source = "math.md §9 (Lamb k-factors, prolate spheroid L/D = 4.64)"});
    v.Field("added_inertia", added_inertia,
            {.unit = "kg*m^2",
             .bounds = ranges::Inertia(true),
             .doc = "added rotational inertia magnitudes (-K_pdot, -M_qdot, -N_rdot)",
             .source = "math.md §9"});
    v.Field("roll_damping_linear", roll_damping_linear,
            {.unit = "N*m*s",
             .bounds = ranges::Damping(true),
             .doc = "linear roll damping K = -k1 p",
             .source = "math.md §9 [proposed]"});
    v.Field("roll_damping_quadratic", roll_damping_quadratic,
            {.unit = "N*m*s^2",
             .bounds = ranges::Damping(true),
             .doc = "quadratic roll damping K = -k2 p|p|",
             .source = "math.md §9 [proposed]"});
    v.Field("rotational_damping_quadratic", rotational_damping_quadratic,
            {.unit = "N*m*s^2",
             .bounds = ranges::Damping(true),
             .doc = "quadratic yaw/pitch damping M = -k q|q|, N = -k r|r|",
             .source = "math.md §9 (strip theory d2y L^3/32)"});
    v.Field("metacentric_height", metacentric_height,
            {.unit = "m",
             .bounds = {-1.0, 1.0},
             .doc = "Y_c: height of the centre of buoyancy above G (negative = unstable)",
             .source = "paper",
             .range_source = "a fraction of the hull radius in practice (the paper's is 0.02 m); 1 m either way is "
                             "beyond any AUV, and a negative value models an unstable hull on purpose"});
    v.Field("thrust_arm", thrust_arm,
            {.unit = "m",
             .bounds = {0.0, 10.0},
             .doc = "|PG|: distance of the wrist centre (thrust point) aft of G",
             .source = "math.md §9",
             .range_source = "the wrist centre sits on the hull: 10 m is the half-length of a 20 m hull (the paper's "
                             "arm is 0.6 m); 0 puts the thrust point at G"});
    v.Field("buoyancy_ratio", buoyancy_ratio,
            {.unit = "",
             .bounds = {0.0, 2.0},
             .doc = "buoyancy B as a fraction of the weight W = m g (1 = neutral)",
             .source = "paper (neutral)",
             .range_source = "0 is no buoyancy at all and 2 a vehicle twice as buoyant as it is heavy; real AUVs are "
                             "trimmed within a few percent of 1"});
    v.Field("munk_moment", munk_moment,
            {.doc = "include the translational added-mass Coriolis terms (Munk moment v_r x M_A v_r and the force w x "
                    "M_A v_r)",
             .source = "docs/plant.md [decision]"});
  }
};

/// Screw propeller (YAML block `propeller`). math.md §4.1. Water density: environment.
struct PropellerParams {
  double diameter{0.2};       ///< D [m]
  double k_t{0.15};           ///< K_T (K_T0 with the advance-ratio model) [-]
  double k_q{0.015};          ///< K_Q (K_Q0) [-]
  double time_constant{0.1};  ///< first-order speed lag τ_n [s] (0 = no lag)
  double rate_limit{100.0};   ///< |ṅ| limit [rev/s²]
  double max_speed{25.0};     ///< |n| limit applied to the set-point [rev/s]
  double wake_fraction{0.1};  ///< w_f: V_a = (1 − w_f) v_r·t_b [-]
  bool advance_ratio{false};  ///< use K_T(J) = K_T0 − a_T J, K_Q(J) = K_Q0 − a_Q J
  double k_t_slope{0.15};     ///< a_T [-]
  double k_q_slope{0.012};    ///< a_Q [-]
  int spin_direction{+1};     ///< +1: n > 0 turns the screw right-handed about +t_b

  template <class V>
  void Visit(V& v) {
    v.Field("diameter", diameter,
            {.unit = "m", .bounds = ranges::Size(false), .doc = "propeller diameter D", .source = "paper"});
    v.Field("k_t", k_t,
            {.unit = "",
             .bounds = ranges::ScrewCoefficient(true),
             .doc = "thrust coefficient K_T (K_T0 with the advance-ratio model)",
             .source = "math.md §9 [proposed]"});
    v.Field("k_q", k_q,
            {.unit = "",
             .bounds = ranges::ScrewCoefficient(true),
             .doc = "torque coefficient K_Q (K_Q0 with the advance-ratio model)",
             .source = "paper"});
    v.Field("time_constant", time_constant,
            {.unit = "s",
             .bounds = ranges::Time(true),
             .doc = "first-order lag of the screw speed towards its set-point (0 = none)",
             .source = "docs/plant.md [proposed]"});
    v.Field("rate_limit", rate_limit,
            {.unit = "rev/s^2",
             .bounds = ranges::ShaftRate(false),
             .doc = "limit on |dn/dt|",
             .source = "docs/plant.md [proposed]"});
    v.Field("max_speed", max_speed,
            {.unit = "rev/s",
             .bounds = ranges::ShaftRate(false),
             .doc = "limit on |n| (the set-point is clamped to it)",
             .source = "docs/plant.md [proposed]"});
    v.Field("wake_fraction", wake_fraction,
            {.unit = "",
             .bounds = {0.0, 1.0, false, true},
             .doc = "wake fraction w_f of the axial inflow V_a = (1 - w_f) v_r . t_b",
             .source = "math.md §4.1",
             .range_source = "by its definition V_a = (1 - w_f) V: between 0 (no hull wake) and 1, where the screw "
                             "would see no inflow at all"});
    v.Field("advance_ratio", advance_ratio,
            {.doc = "bilinear K_T(J), K_Q(J) in the advance ratio J = V_a/(n D)",
             .source = "math.md §4.1 (Fossen & Blanke 2000)"});
    v.Field("k_t_slope", k_t_slope,
            {.unit = "",
             .bounds = ranges::ScrewCoefficient(true),
             .doc = "a_T in K_T = K_T0 - a_T J",
             .source = "docs/plant.md [proposed]"});
    v.Field("k_q_slope", k_q_slope,
            {.unit = "",
             .bounds = ranges::ScrewCoefficient(true),
             .doc = "a_Q in K_Q = K_Q0 - a_Q J",
             .source = "docs/plant.md [proposed]"});
    v.Field("spin_direction", spin_direction,
            {.bounds = {-1, 1},
             .doc = "+1: n > 0 turns the screw right-handed about the thrust axis (the duct then counter-rotates, "
                    "sigma_dot < 0); -1: the opposite",
             .source = "docs/plant.md [decision]",
             .range_source = "a handedness: -1 or +1 (the model check refuses 0)"});
  }
};

/// Finned duct and wrist platform (YAML block `duct`). math.md §4.2.
struct DuctParams {
  double k_d{0.05};                  ///< Q_d = −K_d σ̇|σ̇| [N·m·s²/rad²]
  double inertia_axial{0.01};        ///< duct + platform inertia about the thrust axis t [kg·m²]
  double inertia_transverse{0.005};  ///< platform inertia about axes ⊥ t through O [kg·m²]

  template <class V>
  void Visit(V& v) {
    v.Field("k_d", k_d,
            {.unit = "N*m*s^2/rad^2",
             .bounds = ranges::Damping(false),
             .doc = "duct fin torque coefficient, Q_d = -K_d sigma_dot|sigma_dot|",
             .source = "math.md §4.2 [proposed]"});
    v.Field("inertia_axial", inertia_axial,
            {.unit = "kg*m^2",
             .bounds = ranges::ShaftInertia(true),
             .doc = "moving frame (duct, fins, bearing) inertia about the thrust axis",
             .source = "docs/plant.md [proposed]"});
    v.Field("inertia_transverse", inertia_transverse,
            {.unit = "kg*m^2",
             .bounds = ranges::ShaftInertia(true),
             .doc = "moving frame inertia about axes normal to the thrust axis through the wrist centre",
             .source = "docs/plant.md [proposed]"});
  }
};

/// Water and gravity (YAML block `environment`).
struct EnvironmentParams {
  Vec3 current{Vec3::Zero()};  ///< mean water velocity in world {0} [m/s]
  /// Depth profile added to `current`: rows (Y, c_x, c_y, c_z) with Y the world height of G [m]
  /// (strictly increasing) and c the extra water velocity there [m/s]; linear in Y between rows,
  /// held beyond the first and last row. Empty = no profile.
  std::vector<Vec4> current_profile{};
  double current_time_constant{60.0};  ///< Gauss–Markov correlation time [s]
  Vec3 current_sigma{Vec3::Zero()};    ///< stationary std of the variation, per world axis [m/s]
  int seed{1};                         ///< seed of the current variation
  double gravity{kGravity};            ///< g [m/s²]
  double water_density{1025.0};        ///< ρ [kg/m³]

  template <class V>
  void Visit(V& v) {
    v.Field("current", current,
            {.unit = "m/s",
             .bounds = {-10.0, 10.0},
             .doc = "mean water current velocity in world axes (X0, Y0 up, Z0)",
             .source = "scenario",
             .range_source = "the strongest tidal races (Saltstraumen, Moskstraumen) reach about 5 m/s; 10 m/s is "
                             "twice that, five times this vehicle's top speed"});
    v.Field(
        "current_profile", current_profile,
        {.unit = "m, m/s",
         .bounds = ranges::Coordinate(),
         .doc = "depth profile added to current: rows [y, cx, cy, cz] (world height y of G, strictly increasing; extra "
                "current in world axes, each in [-10, 10] m/s), linear in y, held beyond the ends ([] = none)",
         .source = "docs/plant.md"});
    v.Field("current_time_constant", current_time_constant,
            {.unit = "s",
             .bounds = ranges::Time(false),
             .doc = "correlation time of the first-order Gauss-Markov current variation",
             .source = "docs/plant.md [proposed]"});
    v.Field("current_sigma", current_sigma,
            {.unit = "m/s",
             .bounds = {0.0, 10.0},
             .doc = "stationary standard deviation of the current variation per world axis (0 = constant current)",
             .source = "scenario",
             .range_source = "a standard deviation of the current, at most the largest current itself (10 m/s)"});
    v.Field("seed", seed,
            {.bounds = {0.0, 2147483647.0},
             .doc = "seed of the current-variation random sequence",
             .source = "scenario",
             .range_source = "a seed of the random generator: any non-negative 32-bit signed integer, as YAML, JSON "
                             "and Python carry it without loss"});
    v.Field(
        "gravity", gravity,
        {.unit = "m/s^2", .bounds = ranges::Gravity(), .doc = "gravitational acceleration g", .source = "standard"});
    v.Field("water_density", water_density,
            {.unit = "kg/m^3", .bounds = ranges::Density(), .doc = "water density rho (propeller)", .source = "paper"});
  }
};

enum class HullIntegrator { kRk4, kRk2, kSemiImplicitEuler };
inline constexpr std::array<EnumName<HullIntegrator>, 3> kHullIntegratorNames{
    {{HullIntegrator::kRk4, "rk4"},
     {HullIntegrator::kRk2, "rk2"},
     {HullIntegrator::kSemiImplicitEuler, "semi_implicit_euler"}}};

enum class MotorIntegrator { kExact, kSemiImplicitEuler, kRk4 };
inline constexpr std::array<EnumName<MotorIntegrator>, 3> kMotorIntegratorNames{
    {{MotorIntegrator::kExact, "exact"},
     {MotorIntegrator::kSemiImplicitEuler, "semi_implicit_euler"},
     {MotorIntegrator::kRk4, "rk4"}}};

/// Plant step sizes and integrators. The YAML block name is chosen by whoever owns the
/// scenario layout (the scenario puts it in `simulation`).
struct PlantNumerics {
  double dt{1e-3};        ///< plant step [s]
  int motor_substeps{1};  ///< motor sub-steps per plant step [-]
  HullIntegrator hull_integrator{HullIntegrator::kRk2};
  MotorIntegrator motor_integrator{MotorIntegrator::kExact};

  template <class V>
  void Visit(V& v) {
    v.Field(
        "dt", dt,
        {.unit = "s",
         .bounds = {0.0, 0.1, true, false},
         .doc = "plant step (hull, propeller, wrist FK)",
         .source = "docs/plant.md",
         .range_source = "the plant must sample the vehicle loop (at most 10 s a period at its slowest, 0.1 Hz) and "
                         "the paper's 0.5 Hz sine; beyond 0.1 s the explicit hull integrators lose the roll and pitch "
                         "dynamics (periods of a few seconds); positive because every rate divides by it"});
    v.Field("motor_substeps", motor_substeps,
            {.bounds = {1, 100000},
             .doc = "motor sub-steps per plant step (motor step h = dt / motor_substeps)",
             .source = "docs/plant.md",
             .range_source = "at least one; 1e5 sub-steps make a 10 ns motor step at the default dt, beyond which they "
                             "cost time and add no accuracy"});
    v.Enum("hull_integrator", hull_integrator, std::span<const EnumName<HullIntegrator>>(kHullIntegratorNames),
           {.doc = "hull 6-DoF integrator: rk4, rk2 (explicit midpoint) or semi_implicit_euler",
            .source = "docs/plant.md"});
    v.Enum("motor_integrator", motor_integrator, std::span<const EnumName<MotorIntegrator>>(kMotorIntegratorNames),
           {.doc = "motor (i, omega) integrator: exact (zero-order-hold discretisation), semi_implicit_euler or rk4",
            .source = "docs/plant.md"});
  }
};

/// Initial conditions of a run (YAML block `initial`).
struct InitialConditions {
  Vec3 p_0G{Vec3::Zero()};     ///< position of G in {0} [m]
  double heading{0.0};         ///< φ [rad]
  double pitch{0.0};           ///< ψ [rad]
  double roll{0.0};            ///< ϑ [rad]
  double speed{0.0};           ///< surge u over ground [m/s]
  Vec3 motor_q{Vec3::Zero()};  ///< joint offsets from home q_i = θ_i − θ_i^home [rad]
  double prop_speed{0.0};      ///< n [rev/s]

  template <class V>
  void Visit(V& v) {
    v.Field("position", p_0G,
            {.unit = "m", .bounds = ranges::Coordinate(), .doc = "position of G in world axes", .source = "scenario"});
    v.Angle("heading_deg", heading,
            {.unit = "deg",
             .bounds = {-360, 360},
             .doc = "initial heading (paper's rate angle phi)",
             .source = "scenario",
             .range_source = "one turn either way, so a heading can be written in either convention"});
    v.Angle("pitch_deg", pitch,
            {.unit = "deg",
             .bounds = {-89, 89},
             .doc = "initial pitch (paper's trim angle psi)",
             .source = "scenario",
             .range_source = "the Euler angles are singular at ±90° (gimbal lock); the range stops 1° short of it"});
    v.Angle("roll_deg", roll,
            {.unit = "deg",
             .bounds = {-180, 180},
             .doc = "initial roll",
             .source = "scenario",
             .range_source = "half a turn either way covers every roll"});
    v.Field("speed", speed,
            {.unit = "m/s",
             .bounds = {-10.0, 10.0},
             .doc = "initial surge speed over ground",
             .source = "scenario",
             .range_source = "five times this vehicle's top speed of about 1.9 m/s (math.md §7), forward or astern"});
    v.Angle(
        "motor1_q_deg", motor_q[0],
        {.unit = "deg",
         .bounds = {-36000, 36000},
         .doc = "initial joint 1 offset from home",
         .source = "scenario",
         .range_source =
             "100 turns of the joint either way from home; the wrist's working mode is periodic in each joint angle"});
    v.Angle(
        "motor2_q_deg", motor_q[1],
        {.unit = "deg",
         .bounds = {-36000, 36000},
         .doc = "initial joint 2 offset from home",
         .source = "scenario",
         .range_source =
             "100 turns of the joint either way from home; the wrist's working mode is periodic in each joint angle"});
    v.Angle(
        "motor3_q_deg", motor_q[2],
        {.unit = "deg",
         .bounds = {-36000, 36000},
         .doc = "initial joint 3 offset from home",
         .source = "scenario",
         .range_source =
             "100 turns of the joint either way from home; the wrist's working mode is periodic in each joint angle"});
    v.Field("prop_speed", prop_speed,
            {.unit = "rev/s",
             .bounds = {-100.0, 100.0},
             .doc = "initial propeller speed n",
             .source = "scenario",
             .range_source = "6000 rpm either way, four times the default speed limit of the screw "
                             "(propeller.max_speed, 25 rev/s), which then clamps it"});
  }
};

}  // namespace swan
