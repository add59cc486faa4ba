// The screw propeller: speed lag and rate limit, thrust and torque with the optional advance-ratio
// correction (math.md §4.1).
#include <algorithm>
#include <cmath>

#include "plant_internal.hpp"
#include "swan/plant/plant.hpp"
#include "swan/wrist/thrust.hpp"

namespace swan {

PropellerForces CalcPropeller(const PlantModel& m, double n, double axial_speed) {
  const PropellerParams& p = m.propeller();
  const PropellerCoefficients c{m.environment().water_density, p.diameter, p.k_t, p.k_q};
  PropellerForces f{PropellerThrust(c, n), PropellerTorque(c, n)};  // math.md §4.1
  if (p.advance_ratio) {
    // K(J) = K0 − a J with J = V_a/(n D): T = ρD⁴K_T0 n|n| − ρD³ a_T V_a |n| (Fossen & Blanke 2000).
    const double rho = m.environment().water_density, d = p.diameter;
    const double v_a = (1.0 - p.wake_fraction) * axial_speed;
    f.thrust -= rho * d * d * d * p.k_t_slope * v_a * std::abs(n);
    f.torque -= rho * d * d * d * d * p.k_q_slope * v_a * std::abs(n);
  }
  return f;
}

namespace plant_internal {

void StepPropellerSpeed(const PlantModel& m, double command, double& n) {
  const PropellerParams& p = m.propeller();
  const double dt = m.numerics().dt;
  // First-order lag (exact discretisation) towards the clamped command, then the rate limit.
  const double n_target = std::clamp(command, -p.max_speed, p.max_speed);
  const double n_lag = n_target + (n - n_target) * m.prop_decay();
  n += std::clamp(n_lag - n, -p.rate_limit * dt, p.rate_limit * dt);
}

PropellerForces MeanPropellerForces(const PlantModel& m, double n_start, double n_end, double axial_speed) {
  // Trapezoidal in n: the mean of the forces at the step's start and end speeds.
  const PropellerForces a = CalcPropeller(m, n_start, axial_speed), b = CalcPropeller(m, n_end, axial_speed);
  return {0.5 * (a.thrust + b.thrust), 0.5 * (a.torque + b.torque)};
}

}  // namespace plant_internal
}  // namespace swan
