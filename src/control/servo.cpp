#include "swan/control/servo.hpp"

#include <algorithm>
#include <cmath>

namespace swan {

double CalcServoFeedforward(const ServoParams& p, const ControllerModelParams& m, double theta_ref_rate) {
  // math.md §5: feed-forward from the reference motor speed, never the measured one, so that a
  // motor holding still sees no dither from encoder noise or a stick-slip limit cycle.
  const double w_ref = m.gear_ratio * theta_ref_rate;
  double u_ff = 0.0;
  if (p.friction_compensation) {
    const double ramp = std::clamp(w_ref / p.friction_speed_band, -1.0, 1.0);
    const double torque = p.friction_torque * ramp + m.viscous_friction * w_ref;
    u_ff += m.motor_resistance / m.torque_constant * torque;
  }
  if (p.back_emf_feedforward) u_ff += m.back_emf_constant * w_ref;
  return u_ff;
}

ServoOutput StepServo(const ServoParams& p, const ControllerModelParams& m, double theta_ref, double theta_ref_rate,
                      double theta, double dt, ServoState& state) {
  ServoOutput out;
  const double e = theta_ref - theta;
  out.error = e;

  if (!state.primed) {
    state.prev_error = e;
    state.error_rate = 0.0;
    state.primed = true;
  } else if (dt > 0.0) {
    // Filtered derivative ė_f: first-order low-pass of the backward difference, discretised
    // exactly for a piecewise-constant input.
    const double raw = (e - state.prev_error) / dt;
    const double a = 1.0 - state.filter_decay(dt, p.t_f);
    state.error_rate += a * (raw - state.error_rate);
    state.prev_error = e;
  }

  out.feedforward = CalcServoFeedforward(p, m, theta_ref_rate);
  const double u_pd = p.k_y * (e + p.t_d * state.error_rate);
  const double u_unsat = u_pd + state.integral + out.feedforward;
  out.voltage = std::clamp(u_unsat, -p.u_max, p.u_max);
  out.saturated = std::abs(u_unsat) > p.u_max;

  // Conditional integration: integrate only when the amplifier is not saturated, or when the
  // error drives the demand back out of saturation. The integral alone never exceeds u_max.
  if (p.t_i > 0.0 && dt > 0.0) {
    const bool winding_up = out.saturated && (u_unsat > 0.0) == (e > 0.0);
    if (!winding_up) {
      state.integral = std::clamp(state.integral + p.k_y * dt / p.t_i * e, -p.u_max, p.u_max);
    }
  }
  return out;
}

}  // namespace swan
