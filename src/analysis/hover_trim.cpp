// The trim of hovering at rest over the ground in a steady uniform current, and the largest cross
// current a preset heading holds (docs/linearization.md §8, math.md §7.2).
#include "swan/analysis/hover_trim.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>

#include "swan/common/format.hpp"
#include "swan/common/rotation.hpp"
#include "swan/wrist/thrust.hpp"

namespace swan {
namespace {

using Vec3d = Eigen::Vector3d;
using Vec6d = Eigen::Matrix<double, 6, 1>;
using Mat6d = Eigen::Matrix<double, 6, 6>;

// z = (ψ, ϑ, n, δd, δr, τ_roll) (kHoverFreeNames).
enum : int { kZPitch = 0, kZRoll, kZProp, kZDeltaD, kZDeltaR, kZTorque };

// At rest over ground: every velocity and rate zero, the attitude (φ, ψ, ϑ), n at its set-point.
VehicleState HoverState(double heading, const Vec6d& z) {
  VehicleState x = VehicleState::Zero();
  x[kXHeading] = heading;
  x[kXPitch] = z[kZPitch];
  x[kXRoll] = z[kZRoll];
  x[kXProp] = z[kZProp];
  return x;
}

VehicleInput HoverInput(const Vec6d& z) {
  VehicleInput u;
  u << z[kZDeltaD], z[kZDeltaR], z[kZProp], z[kZTorque];
  return u;
}

// The six balances (u̇, v̇, ẇ, ṗ, q̇, ṙ): the plant's hull derivative with the current.
Vec6d Residual(const PlantModel& m, double heading, const Vec3d& c, const Vec6d& z) {
  return VehicleDerivative(m, HoverState(heading, z), HoverInput(z), c).segment<6>(kXu);
}

// Relative velocity ν_r = −R_0bᵀ c in body axes at attitude (φ, ψ, ϑ).
Vec3d RelativeVelocity(double heading, double pitch, double roll, const Vec3d& c) {
  return -(RotationFromEuler({heading, pitch, roll}).transpose() * c);
}

// Level hull, thrust along the axis balancing the axial drag of the relative flow.
Vec6d InitialGuess(const PlantModel& m, double heading, const Vec3d& c) {
  const double u_r = RelativeVelocity(heading, 0.0, 0.0, c).x();
  const double thrust = m.hull().d2x * u_r * u_r;
  const double n = m.thrust_gain() > 0.0 ? std::sqrt(thrust / m.thrust_gain()) : 0.0;
  Vec6d z = Vec6d::Zero();
  z[kZProp] = u_r >= 0.0 ? n : -n;
  return z;
}

// Newton with a forward-difference Jacobian, a minimum-norm step (the Jacobian is singular where
// T = 0) and a backtracking line search on |r|.
bool Newton(const PlantModel& m, double heading, const Vec3d& c, Vec6d& z, int& iterations, double& residual) {
  Vec6d r = Residual(m, heading, c, z);
  for (iterations = 0; iterations < 80; ++iterations) {
    residual = r.cwiseAbs().maxCoeff();
    if (!std::isfinite(residual)) return false;
    if (residual < 1e-12) return true;
    Mat6d J;
    for (int j = 0; j < 6; ++j) {
      Vec6d zh = z;
      const double h = 1e-7 * std::max(1.0, std::abs(z[j]));
      zh[j] += h;
      J.col(j) = (Residual(m, heading, c, zh) - r) / h;
    }
    const Vec6d step = J.completeOrthogonalDecomposition().solve(-r);
    if (!step.allFinite()) return false;
    double t = 1.0;
    Vec6d z_new = z + step, r_new = Residual(m, heading, c, z_new);
    while (!(r_new.norm() < (1.0 - 1e-4 * t) * r.norm()) && t > 1e-6) {
      t *= 0.5;
      z_new = z + t * step;
      r_new = Residual(m, heading, c, z_new);
    }
    if (t <= 1e-6) return residual < 1e-9;  // no more progress: accept only a converged point
    z = z_new;
    r = r_new;
  }
  residual = r.cwiseAbs().maxCoeff();
  return residual < 1e-9;
}

// The refusal of a converged point outside the vehicle's limits ("" when inside them).
std::string LimitReason(const PlantModel& m, const Vec6d& z, double max_roll_torque) {
  const WristParams& w = m.wrist().params();
  const double deg = 180.0 / M_PI;
  const double tilt = std::acos(std::clamp(ThrustAxisBody({z[kZDeltaD], z[kZDeltaR]}).x(), -1.0, 1.0));
  if (std::abs(z[kZPitch]) >= 0.5 * M_PI || std::abs(z[kZRoll]) >= 0.5 * M_PI) {
    return Printf("Newton reached pitch %.3g deg, roll %.3g deg (beyond ±90°)", z[kZPitch] * deg, z[kZRoll] * deg);
  }
  if (std::abs(z[kZDeltaR]) > w.delta_r_max) {
    return Printf("it needs delta_r = %.3g deg, beyond the wrist's delta_r_max = %.3g deg", z[kZDeltaR] * deg,
                  w.delta_r_max * deg);
  }
  if (std::abs(z[kZDeltaD]) > w.delta_d_max) {
    return Printf("it needs delta_d = %.3g deg, beyond the wrist's delta_d_max = %.3g deg", z[kZDeltaD] * deg,
                  w.delta_d_max * deg);
  }
  if (tilt > m.wrist().tilt_limit()) {
    return Printf("it needs a thrust-axis tilt of %.3g deg, beyond the wrist's limit of %.3g deg", tilt * deg,
                  m.wrist().tilt_limit() * deg);
  }
  if (std::abs(z[kZProp]) > m.propeller().max_speed) {
    return Printf("it needs n = %.3g rev/s, beyond propeller.max_speed = %.3g rev/s", z[kZProp],
                  m.propeller().max_speed);
  }
  if (std::abs(z[kZTorque]) > max_roll_torque) {
    return Printf("it needs a roll torque of %.3g N m along the thrust axis, beyond the duct's %.3g N m", z[kZTorque],
                  max_roll_torque);
  }
  return "";
}

// The balance Newton left unmet: the state name of the largest residual.
std::string_view UnmetBalance(const PlantModel& m, double heading, const Vec3d& c, const Vec6d& z) {
  Eigen::Index i = 0;
  Residual(m, heading, c, z).cwiseAbs().maxCoeff(&i);
  return VehicleStateNames()[static_cast<std::size_t>(i)];
}

}  // namespace

double IntoCurrentHeading(const Vec3d& c) {
  if (c.x() == 0.0 && c.z() == 0.0) return 0.0;
  return std::atan2(c.z(), -c.x());
}

Vec3d CurrentAtHeading(double heading, double along, double cross, double vertical) {
  // Level x_b and z_b in {0} at heading φ (math.md §1.3): (cos φ, 0, −sin φ), (sin φ, 0, cos φ).
  const Vec3d ahead(std::cos(heading), 0.0, -std::sin(heading)), starboard(std::sin(heading), 0.0, std::cos(heading));
  return -along * ahead + cross * starboard + Vec3d(0.0, vertical, 0.0);
}

HoverTrimResult FindHoverTrim(const PlantModel& m, const HoverTrimRequest& q) {
  HoverTrimResult out;
  const Vec3d& c = q.current_earth;
  out.current_earth = c;
  out.heading = q.heading_mode == HoverHeading::kIntoCurrent ? IntoCurrentHeading(c) : q.heading;
  if (!c.allFinite() || !std::isfinite(out.heading)) {
    out.reason = "the hover trim needs a finite current and heading";
    return out;
  }
  Vec6d z = q.use_guess ? q.guess : InitialGuess(m, out.heading, c);
  const bool converged = Newton(m, out.heading, c, z, out.iterations, out.residual);
  if (!converged) {
    out.reason = Printf(
        "no hover found in the current (%.3g, %.3g, %.3g) m/s at heading %.3g deg (Newton did not converge: the d%s/dt "
        "balance is left at %.3g)",
        c.x(), c.y(), c.z(), out.heading * 180.0 / M_PI, std::string(UnmetBalance(m, out.heading, c, z)).c_str(),
        out.residual);
  } else if (const std::string limit = LimitReason(m, z, q.max_roll_torque); !limit.empty()) {
    out.reason = Printf("the current (%.3g, %.3g, %.3g) m/s cannot be held at heading %.3g deg: %s", c.x(), c.y(),
                        c.z(), out.heading * 180.0 / M_PI, limit.c_str());
  }
  out.ok = out.reason.empty();
  out.free_values = z;
  out.pitch = z[kZPitch];
  out.roll = z[kZRoll];
  out.prop_speed = z[kZProp];
  out.delta_d = z[kZDeltaD];
  out.delta_r = z[kZDeltaR];
  out.roll_torque = z[kZTorque];
  out.x = HoverState(out.heading, z);
  out.u = HoverInput(z);
  out.relative_velocity = RelativeVelocity(out.heading, z[kZPitch], z[kZRoll], c);
  const Vec3d t_b = ThrustAxisBody({z[kZDeltaD], z[kZDeltaR]});
  out.thrust = CalcPropeller(m, z[kZProp], out.relative_velocity.dot(t_b)).thrust;
  return out;
}

double RollTorqueBound(const PlantModel& m, double duct_rate_max) {
  return m.duct().k_d * duct_rate_max * duct_rate_max;
}

HoldableCrossCurrent LargestHoldableCrossCurrent(const PlantModel& m, double heading, double along,
                                                 double max_roll_torque, double cross_hi, double tolerance) {
  HoldableCrossCurrent out;
  out.along = along;
  HoverTrimRequest q{.current_earth = CurrentAtHeading(heading, along, 0.0), .heading = heading};
  q.max_roll_torque = max_roll_torque;
  HoverTrimResult last = FindHoverTrim(m, q);
  ++out.trims;
  if (!last.ok) {
    out.reason = last.reason;
    return out;
  }
  // Tries the cross component c: a trim started from the last one held; moves the bracket.
  double lo = 0.0, hi = cross_hi;
  auto holds = [&](double cross) {
    q.current_earth = CurrentAtHeading(heading, along, cross);
    q.use_guess = true;
    q.guess = last.free_values;
    const HoverTrimResult t = FindHoverTrim(m, q);
    ++out.trims;
    if (t.ok) {
      lo = cross;
      last = t;
    } else {
      hi = cross;
      out.reason = t.reason;
    }
    return t.ok;
  };
  // Scan upwards from a held point in kSteps, then bisect the bracket of the first failure.
  constexpr int kSteps = 40;
  bool found_fail = false;
  for (int k = 1; k <= kSteps && !found_fail; ++k) found_fail = !holds(cross_hi * k / kSteps);
  out.ok = true;
  out.bounded = found_fail;
  while (found_fail && hi - lo > tolerance) static_cast<void>(holds(0.5 * (lo + hi)));
  out.cross_max = lo;
  out.at_limit = last;
  return out;
}

}  // namespace swan
