#pragma once
/// The simulated vehicle: hull 6-DoF (Fossen form) with added mass, quadratic damping on the
/// velocity relative to the water, metacentric restoring; screw propeller with a speed lag; finned
/// duct; three DC drives with stick–slip friction, coupled through the wrist Jacobian; wrist FK for
/// the live thrust axis. math.md §1, §2, §4, §5; full description in docs/plant.md.
///
/// Frames: world {0} Y up; body {b} at G, x forward, y up, z starboard; wrist {s} with z_s = x_b.
/// As in MuJoCo's split of qpos/qvel from the rest of mjData, what the step integrates
/// (PlantState) is kept apart from what it only carries from one step to the next (PlantScratch).
/// Usage: model = PlantModel::Build(...); s = MakeInitialState(model, ic); w = MakeScratch(model, s);
///        loop { status = StepPlant(model, cmd, s, w, &out); sensors = Measure(model, s, w, t); }
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "swan/common/error.hpp"
#include "swan/common/random.hpp"
#include "swan/common/rotation.hpp"
#include "swan/common/signals.hpp"
#include "swan/common/types.hpp"
#include "swan/plant/drive.hpp"
#include "swan/plant/plant_params.hpp"
#include "swan/wrist/wrist.hpp"

namespace swan {

/// Validated, immutable plant.
class PlantModel {
 public:
  /// Appends a violation to `problems` (keys `vehicle.*`, `propeller.*`, `duct.*`, `drives.*`,
  /// `environment.*`, `simulation.*` for the numerics) for every parameter out of bounds or
  /// inconsistent; the model is meaningful only when none was appended.
  static PlantModel Build(const HullParams& hull, const PropellerParams& propeller, const DuctParams& duct,
                          const DriveParams& drives, const EnvironmentParams& environment,
                          const PlantNumerics& numerics, const WristModel& wrist, std::vector<Violation>& problems);
  /// The same for parameters expected to be valid: throws ConfigError listing the problems.
  static PlantModel Build(const HullParams& hull, const PropellerParams& propeller, const DuctParams& duct,
                          const DriveParams& drives, const EnvironmentParams& environment,
                          const PlantNumerics& numerics, const WristModel& wrist);

  const HullParams& hull() const { return hull_; }
  const PropellerParams& propeller() const { return propeller_; }
  const DuctParams& duct() const { return duct_; }
  const DriveParams& drives() const { return drives_; }
  const EnvironmentParams& environment() const { return environment_; }
  const PlantNumerics& numerics() const { return numerics_; }
  const WristModel& wrist() const { return wrist_; }

  const Mat6& mass_matrix() const { return mass_; }  ///< M_RB + M_A [kg, kg·m²]
  const Mat6& mass_matrix_inverse() const { return mass_inv_; }
  /// Diagonal of (M_RB + M_A)⁻¹: the mass matrix is diagonal (CG at the origin, principal axes).
  const Vec6& mass_inverse_diagonal() const { return mass_inv_diag_; }
  double weight() const { return weight_; }                    ///< W = m g [N]
  double buoyancy() const { return buoyancy_; }                ///< B [N]
  double motor_step() const { return motor_step_; }            ///< h = dt / motor_substeps [s]
  double stick_band() const { return stick_band_; }            ///< D_v in use [rad/s]
  double static_friction() const { return static_friction_; }  ///< M_s [N·m]
  const DriveDiscretisation& drive_discretisation() const { return drive_zoh_; }
  double thrust_gain() const { return thrust_gain_; }      ///< ρ D⁴ K_T [N·s²]
  double torque_gain() const { return torque_gain_; }      ///< ρ D⁵ K_Q [N·m·s²]
  double prop_decay() const { return prop_decay_; }        ///< exp(−dt/τ_n) (0 without lag)
  double current_decay() const { return current_decay_; }  ///< Gauss–Markov exp(−dt/τ_c)
  double current_gain() const { return current_gain_; }    ///< sqrt(1 − exp(−2 dt/τ_c))
  bool current_varies() const { return current_varies_; }  ///< any current_sigma > 0

 private:
  HullParams hull_;
  PropellerParams propeller_;
  DuctParams duct_;
  DriveParams drives_;
  EnvironmentParams environment_;
  PlantNumerics numerics_;
  WristModel wrist_;
  Mat6 mass_{Mat6::Identity()};
  Mat6 mass_inv_{Mat6::Identity()};
  Vec6 mass_inv_diag_{Vec6::Ones()};
  double weight_{0.0}, buoyancy_{0.0};
  double motor_step_{0.0}, stick_band_{0.0}, static_friction_{0.0};
  DriveDiscretisation drive_zoh_{};
  double thrust_gain_{0.0}, torque_gain_{0.0};
  double prop_decay_{0.0};                         // exp(−dt/τ_n)
  double current_decay_{0.0}, current_gain_{0.0};  // Gauss–Markov exact discretisation
  bool current_varies_{false};
};

/// What the step integrates: the physical state of hull, drives, joints, propeller and water.
/// A plain value (no pointers), copyable, bitwise reproducible.
struct PlantState {
  double t{0.0};                         ///< simulated time [s]
  Vec3 p_0G{Vec3::Zero()};               ///< position of G in {0} [m]
  Quat q_0b{Quat::Identity()};           ///< attitude, body → world (unit)
  Vec3 v_b{Vec3::Zero()};                ///< velocity of G over ground in {b} (u, v, w) [m/s]
  Vec3 w_b{Vec3::Zero()};                ///< body rates (p, q, r) [rad/s]
  std::array<MotorState, 3> motor{};     ///< the three drives
  Vec3 theta{Vec3::Zero()};              ///< joint angles θ_i, absolute multi-turn, output side [rad]
  double prop_speed{0.0};                ///< n [rev/s]
  Vec3 current_variation{Vec3::Zero()};  ///< Gauss–Markov variation δv_c of the current, in {0} [m/s]
};

/// cos θ_i, sin θ_i of the proximal joint axes, carried from step to step by angle addition over
/// the joint increments (CarriedAngle); they belong to the joint angles `theta`.
struct JointTrig : CarriedAngle {
  Vec3 theta{Vec3::Zero()};
  Vec3 cos_theta{Vec3::Ones()};
  Vec3 sin_theta{Vec3::Zero()};
};

/// The state of the Gauss–Markov current's random numbers: splitmix64 uniforms turned into normal
/// pairs by Marsaglia's polar method, the second of a pair kept for the next draw.
struct GaussianStream {
  std::uint64_t state{0};  ///< SplitMix64 state
  PolarNormal normal{};    ///< the second normal of the last pair, if any
};

/// What the step carries from one call to the next besides the state: the wrist pose solved at
/// PlantState::theta (and the warm start of the next FK), the last joint accelerations, carried
/// trigonometry and the random-number state. MakeScratch(model, state) builds it for a state; it
/// must then follow that state through StepPlant.
struct PlantScratch {
  Mat3 R_sp{Mat3::Identity()};       ///< platform orientation in {s} at `theta` (FK)
  Quat q_sp{Quat::Identity()};       ///< R_sp as a unit quaternion (the FK warm start)
  Mat3 J_inv{Mat3::Zero()};          ///< ω_s = J⁻¹ θ̇ at `theta` (zero when singular)
  bool wrist_singular{false};        ///< J could not be inverted at `theta`
  Vec3 fk_correction{Vec3::Zero()};  ///< last step's second-order FK predictor term [rad]
  Vec3 theta_accel{Vec3::Zero()};    ///< last drive sub-step's joint accelerations θ̈ [rad/s²]
  JointTrig joint_trig{};            ///< cos θ_i, sin θ_i for the next FK
  GaussianStream random{};           ///< the current variation's random numbers
  EulerCarry attitude{};             ///< heading, pitch, roll of q_0b, carried (Measure reads them)
};

enum class StepStatus {
  kOk,             ///< advanced by numerics.dt
  kNonFinite,      ///< a command or the state became NaN/inf or exploded; state not trustworthy
  kFkFailed,       ///< wrist FK found no solution in the working mode; FK cache kept
  kWristSingular,  ///< the wrist Jacobian could not be inverted; motor coupling skipped this step
};

/// Per-step diagnostics (values over the step just taken unless noted).
struct PlantOutputs {
  double thrust{0.0};                 ///< T along t_b [N]
  double prop_torque{0.0};            ///< Q_T = ρD⁵K_Q n|n| (reaction on the vehicle is −s Q_T t_b) [N·m]
  double duct_torque{0.0};            ///< water torque on the duct about t, Q_d = −K_d σ̇|σ̇| (step mean) [N·m]
  double duct_rate{0.0};              ///< σ̇ = t_s·ω_s at the end of the step [rad/s]
  Vec3 t_b{1.0, 0.0, 0.0};            ///< thrust axis used, body axes (its tilt is acos(t_b.x()))
  Vec3 current_0{Vec3::Zero()};       ///< water velocity in {0} used this step [m/s]
  Vec3 motor_voltage{Vec3::Zero()};   ///< voltages applied after saturation (last sub-step) [V]
  Vec3 motor_load{Vec3::Zero()};      ///< load torque at each shaft τ_i/(i_g η_g) (last sub-step) [N·m]
  Vec3 motor_friction{Vec3::Zero()};  ///< friction torque at each shaft (last sub-step) [N·m]
  std::array<bool, 3> motor_stuck{};  ///< stick phase at the end of the step
  Vec3 joint_torque{Vec3::Zero()};    ///< τ = J⁻ᵀ m_s at the joints (last sub-step) [N·m]
  FkStatus fk_status{FkStatus::kOk};
  Vec3 force_b{Vec3::Zero()};   ///< total external force on the hull at the step start, {b} [N]
  Vec3 moment_b{Vec3::Zero()};  ///< total external moment about G at the step start, {b} [N·m]
};

/// The initial state: attitude from (heading, pitch, roll), surge speed, joint angles θ_home + q,
/// propeller speed; drives stuck when there is dry friction.
PlantState MakeInitialState(const PlantModel& m, const InitialConditions& ic);

/// The scratch of state s: wrist FK at s.theta, attitude angles of s.q_0b, the random numbers
/// seeded from environment.seed (they start over). Throws std::invalid_argument when FK of the
/// joint angles fails.
PlantScratch MakeScratch(const PlantModel& m, const PlantState& s);

/// Advances the plant by numerics.dt. Never throws, never allocates.
[[nodiscard]] StepStatus StepPlant(const PlantModel& m, const ActuatorCommand& cmd, PlantState& s, PlantScratch& w,
                                   PlantOutputs* out = nullptr);

/// The live thrust-axis deflections (δd, δr) of the wrist pose in w [rad].
Deflection ThrustDeflection(const PlantScratch& w);

/// The live multi-turn duct angle σ of the wrist pose (s.theta, w.R_sp) [rad].
double DuctAngle(const PlantModel& m, const PlantState& s, const PlantScratch& w);

/// Ideal sensors at state s (time stamp t), with the attitude angles w carries for s.
SensorData Measure(const PlantModel& m, const PlantState& s, const PlantScratch& w, double t);

// ---- building blocks (public for tests, benchmarks and diagnostics) --------------------------

/// Hull rigid-body state used by the hull derivative.
struct HullState {
  Vec3 p_0G{Vec3::Zero()};
  Quat q_0b{Quat::Identity()};
  Vec3 v_b{Vec3::Zero()};
  Vec3 w_b{Vec3::Zero()};
};
struct HullDerivative {
  Vec3 p_dot{Vec3::Zero()};                        ///< ṗ_0G [m/s]
  Eigen::Vector4d q_dot{Eigen::Vector4d::Zero()};  ///< q̇ (w, x, y, z)
  Vec6 nu_dot{Vec6::Zero()};                       ///< (v̇_b, ẇ_b)
};
/// Hull derivative: (M_RB+M_A) ν̇ = τ_ext − C_RB(ν)ν − C_A(ν_r)ν_r − D(ν_r)ν_r + g(η) + M_A ν̇_c,
/// with ν_r = ν − (R_0bᵀ v_c0, 0) and ν̇_c = (−ω×v_c,b, 0) for a constant world current.
/// tau_ext = (force, moment about G) in {b}. math.md §2.
HullDerivative CalcHullDerivative(const PlantModel& m, const HullState& x, const Vec6& tau_ext, const Vec3& current_0);
/// Hull kinetic energy ½ νᵀ (M_RB+M_A) ν [J].
double CalcHullKineticEnergy(const PlantModel& m, const Vec3& v_b, const Vec3& w_b);

/// Water velocity that environment.current_profile adds at world height y of G [m/s]: linear in
/// y between rows (y, c_x, c_y, c_z), the first/last row's value beyond the ends, zero for no
/// rows. Rows must be strictly increasing in y (PlantModel::Build checks). Never allocates.
Vec3 CalcCurrentProfile(std::span<const Vec4> rows, double y);

/// Loads of the wrist drives (math.md §3.5, §4.2, §5).
struct WristLoads {
  Vec3 omega_s{Vec3::Zero()};       ///< platform angular velocity relative to the hull, {s} [rad/s]
  double duct_rate{0.0};            ///< σ̇ = t_s·ω_s [rad/s]
  double duct_torque{0.0};          ///< Q_d = −K_d σ̇|σ̇| [N·m]
  Vec3 moment_s{Vec3::Zero()};      ///< moment the legs deliver to the platform, {s} [N·m]
  Vec3 joint_torque{Vec3::Zero()};  ///< τ = J⁻ᵀ moment_s [N·m]
  Vec3 shaft_torque{Vec3::Zero()};  ///< τ / (i_g η_g) [N·m]
};
/// m_s = I_s ω̇ + ω×(I_s ω) − Q_d t_s with ω = J⁻¹ θ̇, ω̇ ≈ J⁻¹ θ̈ (I_s axisymmetric about t_s).
WristLoads CalcWristLoads(const PlantModel& m, const Mat3& R_sp, const Mat3& J_inv, const Vec3& theta_rate,
                          const Vec3& theta_accel);

/// Propeller thrust T [N] and torque Q_T [N·m] at speed n and axial water speed V_a (before
/// the wake fraction) along t. math.md §4.1.
struct PropellerForces {
  double thrust{0.0};
  double torque{0.0};
};
PropellerForces CalcPropeller(const PlantModel& m, double n, double axial_speed);

}  // namespace swan
