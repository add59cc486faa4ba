#include "swan/control/min_speed.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

double LowBranchAngleOfAttack(const VehicleModelParams& m, double flight_path_angle, double speed) {
  const double k = m.thrust_arm * m.d2y * speed * speed;
  const double c = RestoringMomentScale(m);
  if (!(k > 0.0) || !(c > 0.0)) return 0.0;
  const double g = std::min(std::abs(flight_path_angle), c / (4.0 * k));
  const double alpha = (c - std::sqrt(std::max(0.0, c * c - 4.0 * k * c * g))) / (2.0 * k);
  return flight_path_angle > 0.0 ? -alpha : alpha;
}

double LowBranchMaxClimb(const VehicleModelParams& m, double speed) {
  const double k = m.thrust_arm * m.d2y * speed * speed;
  if (!(k > 0.0)) return kPi / 2;
  return std::min(kPi / 2, RestoringMomentScale(m) / (4.0 * k));
}

double HighBranchLevelAngleOfAttack(const VehicleModelParams& m, double speed) {
  const double k = m.thrust_arm * m.d2y * speed * speed;
  if (!(k > 0.0)) return kPi / 2;
  return std::min(kPi / 2, RestoringMomentScale(m) / k);
}

// math.md §6.5, per unit surge speed: for a trial T/u², the yaw balance gives r/u and the sway
// balance w/u; the surge balance is then solved for T/u² by bisection (its residual grows with T).
SteadyTurn SteadyTurnAt(const VehicleModelParams& m, double delta_r) {
  const double s = std::sin(std::abs(delta_r));
  const double c = std::cos(delta_r);
  SteadyTurn t;
  if (!(s > 0.0) || !(m.yaw_damping > 0.0) || !(m.d2y > 0.0)) {
    t.thrust_per_speed2 = m.d2x;
    t.radius = std::numeric_limits<double>::infinity();
    return t;
  }
  auto evaluate = [&](double thrust) {
    SteadyTurn e;
    e.thrust_per_speed2 = thrust;
    e.rate_per_speed = std::sqrt(m.thrust_arm * thrust * s / m.yaw_damping);
    e.drift = std::sqrt((m.mass * e.rate_per_speed + thrust * s) / m.d2y);
    return e;
  };
  double lo = m.d2x;  // the surge residual T cos δ − d2x − m w r is negative here ...
  double hi = 1e9;    // ... and positive here (T grows faster than w r ∝ T^(3/4))
  for (int i = 0; i < 200 && hi / lo > 1.0 + 1e-12; ++i) {
    const double mid = std::sqrt(lo * hi);
    const SteadyTurn e = evaluate(mid);
    (mid * c - (m.d2x + m.mass * e.drift * e.rate_per_speed) > 0.0 ? hi : lo) = mid;
  }
  t = evaluate(std::sqrt(lo * hi));
  t.radius = std::hypot(1.0, t.drift) / t.rate_per_speed;
  return t;
}

double MinTurnRadius(const VehicleModelParams& m, double delta_max, double speed, double thrust_max) {
  const double u2 = speed * speed;
  if (SteadyTurnAt(m, delta_max).thrust_per_speed2 * u2 <= thrust_max) return SteadyTurnAt(m, delta_max).radius;
  double lo = 0.0;  // fits the thrust
  double hi = std::abs(delta_max);
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (SteadyTurnAt(m, mid).thrust_per_speed2 * u2 <= thrust_max ? lo : hi) = mid;
  }
  return lo > 0.0 ? SteadyTurnAt(m, lo).radius : std::numeric_limits<double>::infinity();
}

double MaxSpeedAtThrust(const VehicleModelParams& m, double thrust_max, double delta_d) {
  return std::sqrt(thrust_max * std::cos(delta_d) / m.d2x);
}

}  // namespace swan
