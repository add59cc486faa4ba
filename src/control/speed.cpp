#include "swan/control/speed.hpp"

#include "swan/wrist/thrust.hpp"

#include <algorithm>
#include <cmath>

namespace swan {

// math.md §4.1: T = ρ D⁴ K_T n|n| inverted (the wrist layer's propeller model).
double PropSpeedForThrust(const VehicleModelParams& m, double thrust) {
  const PropellerCoefficients c{.rho = m.water_density, .diameter = m.prop_diameter, .k_t = m.prop_kt};
  return PropellerSpeedForThrust(c, thrust);
}

SpeedOutput SpeedController::Update(double speed_ref, double speed, double dt, bool freeze) {
  const double e = speed_ref - speed;
  const double feed_forward = m_.d2x * speed_ref * std::abs(speed_ref);
  const double t_min = thrust_min();
  double integral = integral_;
  if (!freeze && p_.ki > 0.0) {
    integral += e * dt;
    const double limit = p_.integral_max / p_.ki;
    integral = std::clamp(integral, -limit, limit);
  }
  const double raw = feed_forward + p_.kp * e + p_.ki * integral;
  const bool saturated = raw > p_.thrust_max || raw < t_min;
  // Anti-windup: accept the new integral only if it does not push further into the limit.
  const bool winds = (raw > p_.thrust_max && e > 0.0) || (raw < t_min && e < 0.0);
  if (!winds) integral_ = integral;
  const double thrust = std::clamp(feed_forward + p_.kp * e + p_.ki * integral_, t_min, p_.thrust_max);
  return {.thrust = thrust, .prop_speed = PropSpeedForThrust(m_, thrust), .saturated = saturated};
}

SpeedOutput SpeedController::Fixed(double thrust) const {
  const double t = std::clamp(thrust, thrust_min(), p_.thrust_max);
  return {.thrust = t, .prop_speed = PropSpeedForThrust(m_, t), .saturated = t != thrust};
}

}  // namespace swan
