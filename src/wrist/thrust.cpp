// Thrust wrench and propeller model (math.md §1.4, §4.1).
#include "swan/wrist/thrust.hpp"

#include <cmath>

namespace swan {

Vec3 ThrustForceBody(double thrust, const Deflection& d) { return thrust * ThrustAxisBody(d); }

Vec3 MomentAboutG(const Vec3& F_b, double arm) {
  // (−l, 0, 0) × (Fx, Fy, Fz) = (0, l Fz, −l Fy)
  return Vec3(0.0, arm * F_b.z(), -arm * F_b.y());
}

Vec3 ThrustMomentBody(double thrust, const Deflection& d, double arm) {
  return MomentAboutG(ThrustForceBody(thrust, d), arm);
}

double PropellerThrust(const PropellerCoefficients& c, double n) {
  const double d2 = c.diameter * c.diameter;
  return c.rho * d2 * d2 * c.k_t * n * std::fabs(n);
}

double PropellerTorque(const PropellerCoefficients& c, double n) {
  const double d2 = c.diameter * c.diameter;
  return c.rho * d2 * d2 * c.diameter * c.k_q * n * std::fabs(n);
}

double PropellerSpeedForThrust(const PropellerCoefficients& c, double thrust) {
  const double d2 = c.diameter * c.diameter;
  const double k = c.rho * d2 * d2 * c.k_t;
  if (!(k > 0.0)) return 0.0;
  return std::copysign(std::sqrt(std::fabs(thrust) / k), thrust);
}

}  // namespace swan
