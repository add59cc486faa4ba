#pragma once
/// Joint-angle servo of one wrist motor (math.md §5): PID on the joint (output) angle with a
/// filtered derivative, conditional-integration anti-windup, voltage saturation, and the
/// friction / back-EMF feed-forward computed from the REFERENCE motor speed.
#include "swan/common/decay.hpp"
#include "swan/control/tvc_params.hpp"

namespace swan {

/// What one servo update did (for telemetry and tests).
struct ServoOutput {
  double voltage{0.0};      ///< saturated amplifier demand [V]
  double feedforward{0.0};  ///< u_ff part before saturation [V]
  double error{0.0};        ///< θ* − θ [rad]
  bool saturated{false};    ///< |unsaturated demand| > u_max
};

/// Plain state of one servo loop.
struct ServoState {
  double integral{0.0};      ///< integral action, in volts
  double prev_error{0.0};    ///< previous error [rad]
  double error_rate{0.0};    ///< filtered error derivative [rad/s]
  bool primed{false};        ///< false until the first update (no derivative kick)
  DecayFactor filter_decay;  ///< exp(−dt/T_f) of the derivative filter, cached
};

/// Feed-forward voltage u_ff = (R/K_m)(M̂_r sat(ω_m*/ω_ε) + b̂ ω_m*) + K_ω ω_m* with
/// ω_m* = i_g θ̇* (math.md §5); each part obeys its switch in ServoParams.
double CalcServoFeedforward(const ServoParams& p, const ControllerModelParams& m, double theta_ref_rate);

/// One PID step. theta_ref, theta [rad] joint angles (multi-turn), theta_ref_rate [rad/s]
/// reference joint rate (feed-forward only), dt [s] servo period (dt ≤ 0 holds the derivative
/// and integral). Never allocates, never throws.
ServoOutput StepServo(const ServoParams& p, const ControllerModelParams& m, double theta_ref, double theta_ref_rate,
                      double theta, double dt, ServoState& state);

}  // namespace swan
