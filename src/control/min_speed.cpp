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

double MaxSpeedAtThrust(const VehicleModelParams& m, double thrust_max, double delta_d) {
  return std::sqrt(thrust_max * std::cos(delta_d) / m.d2x);
}

}  // namespace swan
