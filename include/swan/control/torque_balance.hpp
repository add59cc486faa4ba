#pragma once
/// Duct torque balance and roll loop (math.md §4.2, §8 step 4).
///
/// Sign convention (see docs/control-tvc.md): n > 0 spins the propeller right-handed about the
/// thrust axis t; σ̇ > 0 spins the duct right-handed about t. The propeller reaction on the hull
/// about t is −Q_T with Q_T = ρD⁵K_Q n|n|, the duct-drive reaction on the hull is −K_d σ̇|σ̇|,
/// so the propulsor roll moment on the hull is M_x = −cos ε (Q_T + K_d σ̇|σ̇|). Zero roll moment
/// needs σ̇ = −k_σ n (the duct counter-rotates), k_σ = sqrt(ρD⁵K_Q/K_d). This matches the plant
/// (plant.hpp: reaction −s Q_T t_b, water torque on the duct Q_d = −K_d σ̇|σ̇|). For a left-handed
/// screw (ControllerModelParams::spin_direction = −1) Q_T and the feed-forward change sign.
#include "swan/control/tvc_params.hpp"
#include "swan/wrist/thrust.hpp"

namespace swan {

/// The controller's propeller estimate (ρ, D, K_T, K_Q of controller.model) for swan/wrist/thrust.hpp.
PropellerCoefficients PropellerEstimate(const ControllerModelParams& m);
/// k_σ = sqrt(ρ D⁵ K_Q / K_d) [rad/s per rev/s] from the controller's estimates.
double CalcDuctSpeedRatio(const ControllerModelParams& m);
/// Estimated propeller torque about +t, Q̂_T = s ρ D⁵ K_Q n|n| [N·m] (s = spin_direction), n in rev/s.
double CalcPropTorqueEstimate(const ControllerModelParams& m, double prop_speed);

/// Duct rates of one torque-balance step. σ̇* = σ̇_n + σ̇_ϑ.
struct TorqueBalanceOutput {
  double rate{0.0};             ///< σ̇* total, after the limit [rad/s]
  double rate_ff{0.0};          ///< σ̇_n = −k_σ n (limited) [rad/s]
  double rate_roll{0.0};        ///< σ̇_ϑ = σ̇* − σ̇_n [rad/s]
  double roll_moment_ref{0.0};  ///< M_x* demanded by the roll loop [N·m]
  bool clamped{false};          ///< duct_rate_max acted
};

class TorqueBalance {
 public:
  TorqueBalance(const TorqueBalanceParams& p, const ControllerModelParams& m);

  void Reset();
  /// One vehicle-rate step. prop_speed n [rev/s] (measured), roll ϑ [rad], roll_rate p [rad/s],
  /// tilt ε of the thrust axis [rad], dt [s] (integral held when dt ≤ 0).
  const TorqueBalanceOutput& Update(double prop_speed, double roll, double roll_rate, double tilt, double dt);

  const TorqueBalanceOutput& output() const { return out_; }
  double k_sigma() const { return k_sigma_; }
  double roll_integral() const { return roll_int_; }
  const TorqueBalanceParams& params() const { return p_; }

 private:
  TorqueBalanceParams p_;
  ControllerModelParams m_;
  double k_sigma_{0.0};
  double roll_int_{0.0};
  TorqueBalanceOutput out_;
};

}  // namespace swan
