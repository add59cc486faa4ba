#include "swan/control/min_speed.hpp"

#include <algorithm>
#include <cmath>

namespace swan {

// math.md §7: pitch balance |PG|·T sin δd ≥ m g Y_c |sin ψ| with T cos δd = d2x v².
double MinForwardSpeed(const VehicleModelParams& m, double pitch, double delta_d_max) {
  const double authority = m.thrust_arm * m.d2x * std::tan(delta_d_max);
  return std::sqrt(RestoringMomentScale(m) * std::abs(std::sin(pitch)) / authority);
}

double MaxPitchAtSpeed(const VehicleModelParams& m, double speed, double delta_d_max) {
  const double restoring = RestoringMomentScale(m);
  if (restoring <= 0.0) return kPi / 2;
  const double ratio = m.thrust_arm * m.d2x * speed * speed * std::tan(delta_d_max) / restoring;
  return std::asin(std::min(1.0, ratio));
}

// Steady straight flight: T (cos δd, sin δd) = (d2x u², −d2y v|v|) with (u, v) = V (cos α, −sin α),
// so tan|δd| = (d2y/d2x) tan²α; the pitch balance |PG| T |sin δd| = m g Y_c |sin ψ| is the paper's
// bound with T cos δd = d2x u² (math.md §7).
double SteadyAngleOfAttack(const VehicleModelParams& m, double delta_d) {
  return std::atan(std::sqrt(std::tan(std::abs(delta_d)) * m.d2x / m.d2y));
}

double MinClimbSpeed(const VehicleModelParams& m, double flight_path_angle, double delta_d_max) {
  const double pitch = std::min(kPi / 2, std::abs(flight_path_angle) + SteadyAngleOfAttack(m, delta_d_max));
  return MinForwardSpeed(m, pitch, delta_d_max);
}

double MaxClimbAngle(const VehicleModelParams& m, double speed, double delta_d_max) {
  return std::max(0.0, MaxPitchAtSpeed(m, speed, delta_d_max) - SteadyAngleOfAttack(m, delta_d_max));
}

double MaxSpeedAtThrust(const VehicleModelParams& m, double thrust_max, double delta_d) {
  return std::sqrt(thrust_max * std::cos(delta_d) / m.d2x);
}

}  // namespace swan
