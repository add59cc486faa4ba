#pragma once
/// Steady straight flight of the full nonlinear vehicle (docs/linearization.md §1, §2): the
/// "hull + thrust vector" right-hand side the linearisation differentiates, and the trim at a
/// speed through the water U and a flight-path angle γ.
///
/// The right-hand side is the plant's own hull derivative (CalcHullDerivative) driven by the
/// propulsor wrench the plant applies (StepPlant): thrust T t_b at P, the screw reaction −s Q_T t_b,
/// and the duct's reaction, taken as the balancing +s Q_T t_b plus an input roll torque along t_b
/// (the torque balance of math.md §4.2 is the controller's job; at trim the extra torque is 0).
/// The wrist is treated as a perfect actuator of (δd, δr); the propeller speed keeps its lag.
#include <Eigen/Core>
#include <array>
#include <string>
#include <string_view>

#include "swan/plant/plant.hpp"

namespace swan {

/// Indices of the state x of the hull + thrust-vector model.
enum VehicleStateIndex : int {
  kXu = 0,    ///< surge u [m/s]
  kXv,        ///< heave v (along y_b, up) [m/s]
  kXw,        ///< sway w (along z_b, starboard) [m/s]
  kXp,        ///< roll rate p [rad/s]
  kXq,        ///< yaw rate q (about y_b) [rad/s]
  kXr,        ///< pitch rate r (about z_b) [rad/s]
  kXRoll,     ///< roll ϑ [rad]
  kXPitch,    ///< pitch ψ [rad]
  kXHeading,  ///< heading φ [rad]
  kXDepth,    ///< depth −y_G [m]
  kXProp,     ///< propeller speed n [rev/s]
  kVehicleStates
};
/// Indices of the input of the hull + thrust-vector model.
enum VehicleInputIndex : int {
  kUDeltaD = 0,  ///< δd, thrust deflection in the vertical plane [rad]
  kUDeltaR,      ///< δr, thrust deflection in the horizontal plane [rad]
  kUProp,        ///< n*, propeller speed set-point [rev/s]
  kURollTorque,  ///< roll torque along t_b beyond the duct's balance [N·m]
  kVehicleInputs
};
using VehicleState = Eigen::Matrix<double, kVehicleStates, 1>;
using VehicleInput = Eigen::Matrix<double, kVehicleInputs, 1>;

/// Names of the states and inputs, in index order (as written to linearization.json).
const std::array<std::string_view, kVehicleStates>& VehicleStateNames();
const std::array<std::string_view, kVehicleInputs>& VehicleInputNames();

/// ẋ = f(x, u) of the hull + thrust-vector model (docs/linearization.md §1). (u, v, w) is the
/// velocity over ground, as in PlantState::v_b; `current_0` is a uniform water velocity in {0}
/// (zero: still water, where it is also the velocity through the water). The hull sees the
/// relative velocity v_b − R_0bᵀ current_0 (CalcHullDerivative) and so does the propeller.
VehicleState VehicleDerivative(const PlantModel& m, const VehicleState& x, const VehicleInput& u,
                               const Eigen::Vector3d& current_0 = Eigen::Vector3d::Zero());

/// Which equilibrium of steady straight flight (math.md §7.1).
enum class TrimBranch {
  kLow,   ///< the root with α = 0 on the level line (exists up to the fold)
  kHigh,  ///< the nose-up (climb) / nose-down (dive) root with |α| > m g Y_c/(|PG| d2y U²)
};

struct TrimRequest {
  double speed{1.0};  ///< U, speed through the water [m/s]
  double climb{0.0};  ///< γ, flight-path angle, > 0 climbing [rad]
  TrimBranch branch{TrimBranch::kLow};
};

struct TrimResult {
  bool ok{false};
  std::string reason;  ///< why no trim was returned (empty when ok)
  VehicleState x{VehicleState::Zero()};
  VehicleInput u{VehicleInput::Zero()};
  double pitch{0.0};            ///< ψ [rad]
  double angle_of_attack{0.0};  ///< α = ψ − γ [rad]
  double delta_d{0.0};          ///< [rad]
  double prop_speed{0.0};       ///< n [rev/s]
  double thrust{0.0};           ///< T [N]
  double residual{0.0};         ///< max |(u̇, v̇, ṙ)| at the solution (SI units)
  int iterations{0};
};

/// Newton on the residual (u̇, v̇, ṙ) in the free variables (ψ, n, δd) with a finite-difference
/// Jacobian and a backtracking line search; δr = 0, heading 0, roll 0, no roll torque. Refuses
/// (ok = false, reason) when Newton does not converge or reaches reverse thrust or a pitch or
/// angle of attack beyond ±90°, the requested branch is not the one found (beyond the fold),
/// or the solution needs |δd| beyond the wrist's delta_d_max or n beyond propeller.max_speed.
TrimResult FindTrim(const PlantModel& m, const TrimRequest& request);

}  // namespace swan
