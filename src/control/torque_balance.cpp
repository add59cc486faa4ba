#include "swan/control/torque_balance.hpp"

#include <algorithm>
#include <cmath>

#include "swan/wrist/thrust.hpp"

namespace swan {

double CalcDuctSpeedRatio(const ControllerModelParams& m) {
  // math.md §4.2: ρD⁵K_Q n|n| + K_d σ̇|σ̇| = 0 ⇒ σ̇ = −k_σ n.
  return std::sqrt(m.water_density * std::pow(m.prop_diameter, 5) * m.k_q / m.duct_drag);
}

PropellerCoefficients PropellerEstimate(const ControllerModelParams& m) {
  return {m.water_density, m.prop_diameter, m.k_t, m.k_q};
}

double CalcPropTorqueEstimate(const ControllerModelParams& m, double prop_speed) {
  // Signed about +t: a left-handed screw (spin_direction −1) turns the other way for n > 0.
  return (m.spin_direction < 0 ? -1.0 : 1.0) * PropellerTorque(PropellerEstimate(m), prop_speed);
}

TorqueBalance::TorqueBalance(const TorqueBalanceParams& p, const ControllerModelParams& m)
    : p_(p), m_(m), k_sigma_(CalcDuctSpeedRatio(m)) {}

void TorqueBalance::Reset() {
  roll_int_ = 0.0;
  out_ = TorqueBalanceOutput{};
}

const TorqueBalanceOutput& TorqueBalance::Update(double prop_speed, double roll, double roll_rate, double tilt,
                                                 double dt) {
  const double lim = p_.duct_rate_max;
  out_ = TorqueBalanceOutput{};
  if (p_.mode == TorqueBalanceMode::kOff) return out_;

  const double ff = -(m_.spin_direction < 0 ? -1.0 : 1.0) * k_sigma_ * prop_speed;
  out_.rate_ff = std::clamp(ff, -lim, lim);
  if (p_.mode == TorqueBalanceMode::kFeedforward) {
    out_.rate = out_.rate_ff;
    out_.clamped = std::abs(ff) > lim;
    return out_;
  }

  // math.md §4.2 roll loop: M_x* = −k_ϑ ϑ − k_p p − k_i ∫ϑ; the duct must then supply
  // K_d σ̇|σ̇| = S = −M_x*/cos ε − Q̂_T (both torques act along t, their roll part is cos ε).
  const double m_ref = -p_.k_roll * roll - p_.k_roll_rate * roll_rate - p_.k_roll_int * roll_int_;
  const double cos_tilt = std::max(std::cos(tilt), 0.1);
  const double s = -m_ref / cos_tilt - CalcPropTorqueEstimate(m_, prop_speed);
  const double rate = std::copysign(std::sqrt(std::abs(s) / m_.duct_drag), s);
  out_.roll_moment_ref = m_ref;
  out_.clamped = std::abs(rate) > lim;
  out_.rate = std::clamp(rate, -lim, lim);
  out_.rate_roll = out_.rate - out_.rate_ff;

  // Anti-windup: S grows with ∫ϑ (dS/d∫ϑ = k_i/cos ε > 0), so freeze the integral while the
  // duct rate is saturated in the direction the roll error pushes it.
  if (dt > 0.0) {
    const bool winding_up = out_.clamped && (roll > 0.0) == (s > 0.0);
    if (!winding_up) {
      roll_int_ = std::clamp(roll_int_ + roll * dt, -p_.roll_int_max, p_.roll_int_max);
    }
  }
  return out_;
}

}  // namespace swan
