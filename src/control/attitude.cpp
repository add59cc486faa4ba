#include "swan/control/attitude.hpp"

#include <algorithm>
#include <cmath>

namespace swan {

double AttitudeBlock::UnsaturatedOutput(double e, double integral, double derivative) const {
  return p_.k_y * (p_.t1 * derivative + p_.t2 * e + integral);
}

double AttitudeBlock::Finish(double e, double derivative, double dt, bool freeze) {
  double integral = s_.integral;
  if (!freeze) {
    integral += e * dt;
    // Anti-windup (clamping): the integrator may move towards the limit only until the
    // unsaturated output reaches it, and never further into saturation than it already was.
    const double u_new = UnsaturatedOutput(e, integral, derivative);
    if (p_.k_y > 0.0 && std::abs(u_new) > p_.output_max && e * u_new > 0.0) {
      const double sign = u_new > 0.0 ? 1.0 : -1.0;
      const double at_limit = sign * p_.output_max / p_.k_y - p_.t1 * derivative - p_.t2 * e;
      integral = sign > 0.0 ? std::min(integral, std::max(s_.integral, at_limit))
                            : std::max(integral, std::min(s_.integral, at_limit));
    }
  }
  s_.integral = integral;
  const double u = UnsaturatedOutput(e, integral, derivative);
  s_.saturated = std::abs(u) >= p_.output_max * (1.0 - 1e-12);
  return std::clamp(u, -p_.output_max, p_.output_max);
}

double AttitudeBlock::Update(double e, double dt, bool freeze) {
  if (!s_.initialised) {
    s_.filter = e;
    s_.initialised = true;
  }
  // Exact zero-order-hold step of the first-order filter x' = (e − x)/T_f.
  s_.filter = e + (s_.filter - e) * std::exp(-dt / p_.t_f);
  return Finish(e, (e - s_.filter) / p_.t_f, dt, freeze);
}

double AttitudeBlock::UpdateWithRate(double e, double reference, double rate, double dt, bool freeze) {
  if (!s_.initialised) {  // no kick: D is 0 on the first call, as in the error form
    s_.filter = reference;
    s_.rate_filter = rate;
    s_.derivative = 0.0;
    s_.initialised = true;
    return Finish(e, 0.0, dt, freeze);
  }
  // The error form's D obeys D_k = a·D_{k−1} + (a/T_f)·(e_k − e_{k−1}) (a = exp(−dt/T_f)). Here the
  // increment of e is the set-point's increment (wrapped: r is an angle) minus the angle's
  // increment over the step from the rates, (ω_k + ω_{k−1})/2·dt, instead of the difference of two
  // noisy angle samples. For perfect sensing the two agree to the trapezoid's O(dt³) per step.
  const double a = std::exp(-dt / p_.t_f);
  const double de = WrapPi(reference - s_.filter) - 0.5 * (rate + s_.rate_filter) * dt;
  s_.derivative = a * s_.derivative + (a / p_.t_f) * de;
  s_.filter = reference;
  s_.rate_filter = rate;
  return Finish(e, s_.derivative, dt, freeze);
}

AttitudeRates HeadingPitchRates(const Vec3& w_b, double pitch, double roll) {
  const double c_r = std::cos(roll), s_r = std::sin(roll);
  const double c_p = std::max(std::cos(pitch), 1e-3);
  AttitudeRates out;
  out.heading_rate = (w_b.y() * c_r - w_b.z() * s_r) / c_p;
  out.pitch_rate = w_b.y() * s_r + w_b.z() * c_r;
  return out;
}

void AttitudeController::Reset() {
  heading_.Reset();
  pitch_.Reset();
  thrust_sign_ = +1;
}

bool AttitudeController::UpdateThrustSign(double thrust) {
  // The deflection sign follows the commanded thrust whenever it is non-zero: at small |T| the
  // moment is small, but a held opposite sign would turn the vehicle the wrong way.
  if (thrust > 0.0) thrust_sign_ = +1;
  if (thrust < 0.0) thrust_sign_ = -1;
  return std::abs(thrust) < p_.freeze_thrust;
}

// The moment per radian of deflection is |PG|·|T|: scaling the outputs by T_s/|T| keeps the loop
// gain of the design point T_s at low thrust (docs/guidance.md §11), up to schedule_max.
double AttitudeController::ScheduleFactor(double thrust) const {
  if (!(p_.schedule_thrust > 0.0)) return 1.0;
  const double t = std::abs(thrust);
  if (t >= p_.schedule_thrust) return 1.0;
  return std::min(p_.schedule_max, p_.schedule_thrust / std::max(t, 1e-9));
}

// math.md §1.4 / §8: for T > 0, δr > 0 turns left (φ up) and δd < 0 pitches the nose up.
double AttitudeController::StepHeading(double e, double dt, bool freeze, const AttitudeRates* rates) {
  if (rates != nullptr && p_.derivative == AttitudeDerivative::kRates) {
    return heading_.UpdateWithRate(e, rates->heading_ref, rates->heading_rate, dt, freeze);
  }
  return heading_.Update(e, dt, freeze);
}

double AttitudeController::StepPitch(double e, double dt, bool freeze, const AttitudeRates* rates) {
  if (rates != nullptr && p_.derivative == AttitudeDerivative::kRates) {
    return pitch_.UpdateWithRate(e, rates->pitch_ref, rates->pitch_rate, dt, freeze);
  }
  return pitch_.Update(e, dt, freeze);
}

Deflection AttitudeController::Update(double e_heading, double e_pitch, double thrust, double dt,
                                      const AttitudeRates* rates) {
  const bool freeze = UpdateThrustSign(thrust);
  const double k = ScheduleFactor(thrust);
  const double c_heading =
      std::clamp(k * StepHeading(e_heading, dt, freeze, rates), -p_.heading.output_max, p_.heading.output_max);
  const double c_pitch =
      std::clamp(k * StepPitch(e_pitch, dt, freeze, rates), -p_.pitch.output_max, p_.pitch.output_max);
  return {.delta_d = -thrust_sign_ * c_pitch, .delta_r = thrust_sign_ * c_heading};
}

Deflection AttitudeController::UpdateSaturatedTurn(int turn_sign, double e_heading, double e_pitch, double thrust,
                                                   double dt, const AttitudeRates* rates) {
  const bool freeze = UpdateThrustSign(thrust);
  static_cast<void>(StepHeading(e_heading, dt, true, rates));
  const double c_pitch = StepPitch(e_pitch, dt, freeze, rates);
  const double sign = turn_sign >= 0 ? 1.0 : -1.0;
  return {.delta_d = -thrust_sign_ * c_pitch, .delta_r = thrust_sign_ * sign * p_.heading.output_max};
}

}  // namespace swan
