// The hull + thrust-vector right-hand side and the trim of steady straight flight
// (docs/linearization.md §1, §2).
#include "swan/analysis/trim.hpp"

#include <Eigen/LU>
#include <cmath>

#include "swan/common/format.hpp"
#include "swan/common/rotation.hpp"
#include "swan/wrist/thrust.hpp"

namespace swan {
namespace {

using Vec3d = Eigen::Vector3d;

// The state of steady straight flight at speed U, flight-path angle γ and pitch ψ: α = ψ − γ,
// (u, v) = U (cos α, −sin α), depth changing at −U sin γ (docs/linearization.md §2).
VehicleState TrimState(double speed, double climb, double pitch, double prop_speed) {
  VehicleState x = VehicleState::Zero();
  const double alpha = pitch - climb;
  x[kXu] = speed * std::cos(alpha);
  x[kXv] = -speed * std::sin(alpha);
  x[kXPitch] = pitch;
  x[kXProp] = prop_speed;
  return x;
}

VehicleInput TrimInput(double delta_d, double prop_speed) {
  VehicleInput u = VehicleInput::Zero();
  u[kUDeltaD] = delta_d;
  u[kUProp] = prop_speed;
  return u;
}

// z = (ψ, n, δd) → (u̇, v̇, ṙ).
Vec3d Residual(const PlantModel& m, const TrimRequest& q, const Vec3d& z) {
  const VehicleState dx = VehicleDerivative(m, TrimState(q.speed, q.climb, z[0], z[1]), TrimInput(z[2], z[1]));
  return {dx[kXu], dx[kXv], dx[kXr]};
}

// The starting point of Newton on the requested branch, from the small-angle balance of
// math.md §7.1: k α|α| = c (γ + α), k = |PG| d2y U², c = B Y_c.
Vec3d InitialGuess(const PlantModel& m, const TrimRequest& q) {
  const HullParams& h = m.hull();
  const double U = q.speed, g = q.climb;
  const double k = h.thrust_arm * h.d2y * U * U, c = m.buoyancy() * h.metacentric_height;
  double alpha = 0.0;
  const double sg = g >= 0.0 ? 1.0 : -1.0;
  if (k > 0.0 && c > 0.0) {
    if (q.branch == TrimBranch::kLow) {
      const double disc = c * c - 4.0 * k * c * std::abs(g);
      alpha = -sg * (c - std::sqrt(std::max(disc, 0.0))) / (2.0 * k);
    } else {
      alpha = sg * (c + std::sqrt(c * c + 4.0 * k * c * std::abs(g))) / (2.0 * k);
    }
  }
  const double pitch = g + alpha;
  const double thrust = h.d2x * U * U;
  const double n = std::sqrt(thrust / m.thrust_gain());
  const double arm_thrust = h.thrust_arm * thrust;
  const double sin_dd = arm_thrust > 0.0 ? -c * std::sin(pitch) / arm_thrust : 0.0;
  return {pitch, n, std::asin(std::clamp(sin_dd, -0.9, 0.9))};
}

// Newton with a forward-difference Jacobian and a backtracking line search on |r|.
bool Newton(const PlantModel& m, const TrimRequest& q, Vec3d& z, int& iterations, double& residual) {
  Vec3d r = Residual(m, q, z);
  for (iterations = 0; iterations < 60; ++iterations) {
    residual = r.cwiseAbs().maxCoeff();
    if (!std::isfinite(residual)) return false;
    if (residual < 1e-12) return true;
    Eigen::Matrix3d J;
    for (int j = 0; j < 3; ++j) {
      Vec3d zh = z;
      const double h = 1e-7 * std::max(1.0, std::abs(z[j]));
      zh[j] += h;
      J.col(j) = (Residual(m, q, zh) - r) / h;
    }
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(J);
    if (!lu.isInvertible()) return false;
    const Vec3d step = -lu.solve(r);
    double t = 1.0;
    Vec3d z_new = z + step, r_new = Residual(m, q, z_new);
    while (!(r_new.norm() < (1.0 - 1e-4 * t) * r.norm()) && t > 1e-6) {
      t *= 0.5;
      z_new = z + t * step;
      r_new = Residual(m, q, z_new);
    }
    if (t <= 1e-6) return residual < 1e-9;  // no more progress: accept only a converged point
    z = z_new;
    r = r_new;
  }
  residual = r.cwiseAbs().maxCoeff();
  return residual < 1e-9;
}

}  // namespace

const std::array<std::string_view, kVehicleStates>& VehicleStateNames() {
  static const std::array<std::string_view, kVehicleStates> names{"u",    "v",     "w",       "p",     "q", "r",
                                                                  "roll", "pitch", "heading", "depth", "n"};
  return names;
}

const std::array<std::string_view, kVehicleInputs>& VehicleInputNames() {
  static const std::array<std::string_view, kVehicleInputs> names{"delta_d", "delta_r", "n_cmd", "roll_torque"};
  return names;
}

VehicleState VehicleDerivative(const PlantModel& m, const VehicleState& x, const VehicleInput& u,
                               const Vec3d& current_0) {
  const double heading = x[kXHeading], pitch = x[kXPitch], roll = x[kXRoll];
  HullState hs;
  hs.p_0G = Vec3(0.0, -x[kXDepth], 0.0);
  hs.q_0b = Quat(RotationFromEuler({heading, pitch, roll})).normalized();
  hs.v_b = x.segment<3>(kXu);
  hs.w_b = x.segment<3>(kXp);
  const double tau_n = m.propeller().time_constant;
  const double n = tau_n > 0.0 ? x[kXProp] : u[kUProp];  // no lag: n follows its set-point
  const Vec3 t_b = ThrustAxisBody({u[kUDeltaD], u[kUDeltaR]});
  // The propeller's axial water speed is taken through the water, as StepPlant does.
  const Vec3 v_r = hs.v_b - hs.q_0b.conjugate() * current_0;
  const PropellerForces prop = CalcPropeller(m, n, v_r.dot(t_b));
  // Thrust at P; the screw reaction −s Q_T t_b and the duct's balancing +s Q_T t_b cancel, leaving
  // the input roll torque along t_b.
  const Vec3 force = prop.thrust * t_b;
  Vec6 tau;
  tau << force, MomentAboutG(force, m.hull().thrust_arm) + u[kURollTorque] * t_b;
  const HullDerivative d = CalcHullDerivative(m, hs, tau, current_0);
  VehicleState dx;
  dx.segment<6>(kXu) = d.nu_dot;
  // Euler-angle kinematics of math.md §1.3.
  const double p = x[kXp], q = x[kXq], r = x[kXr];
  const double cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(pitch);
  const double yaw_part = q * cr - r * sr;
  dx[kXHeading] = yaw_part / cp;
  dx[kXPitch] = q * sr + r * cr;
  dx[kXRoll] = p - std::tan(pitch) * yaw_part;
  dx[kXDepth] = -d.p_dot.y();
  dx[kXProp] = tau_n > 0.0 ? (u[kUProp] - x[kXProp]) / tau_n : 0.0;
  return dx;
}

TrimResult FindTrim(const PlantModel& m, const TrimRequest& q) {
  TrimResult out;
  if (!(q.speed > 0.0) || !std::isfinite(q.climb) || std::abs(q.climb) >= 0.5 * M_PI) {
    out.reason = "the trim needs a positive speed and a flight-path angle within ±90°";
    return out;
  }
  Vec3d z = InitialGuess(m, q);
  const bool converged = Newton(m, q, z, out.iterations, out.residual);
  const HullParams& h = m.hull();
  const double k = h.thrust_arm * h.d2y * q.speed * q.speed, c = m.buoyancy() * h.metacentric_height;
  const double alpha = z[0] - q.climb, alpha_fold = k > 0.0 ? c / (2.0 * k) : 0.0;
  const bool on_low = std::abs(alpha) <= alpha_fold;
  const double dd_max = m.wrist().params().delta_d_max;
  const double fold = k > 0.0 ? c / (4.0 * k) : M_PI / 2.0;  // small-angle fold, math.md §7.1
  if (!converged && q.branch == TrimBranch::kLow && std::abs(q.climb) > fold) {
    out.reason = Printf(
        "no low-branch trim at %.3g m/s and %.3g deg: beyond the fold of steady flight at about %.3g deg "
        "(math.md §7.1)",
        q.speed, q.climb * 180.0 / M_PI, fold * 180.0 / M_PI);
  } else if (!converged) {
    out.reason = Printf("no steady flight found at %.3g m/s and %.3g deg (Newton did not converge)", q.speed,
                        q.climb * 180.0 / M_PI);
  } else if (!(z[1] > 0.0) || std::abs(z[0]) >= 0.5 * M_PI || std::abs(alpha) >= 0.5 * M_PI) {
    out.reason =
        Printf("no forward-thrust trim at %.3g m/s and %.3g deg (Newton reached n = %.3g rev/s, pitch %.3g deg)",
               q.speed, q.climb * 180.0 / M_PI, z[1], z[0] * 180.0 / M_PI);
  } else if (c > 0.0 && (q.branch == TrimBranch::kLow) != on_low) {
    out.reason = Printf("no %s-branch trim at %.3g m/s and %.3g deg: beyond the fold of steady flight (math.md §7.1)",
                        q.branch == TrimBranch::kLow ? "low" : "high", q.speed, q.climb * 180.0 / M_PI);
  } else if (std::abs(z[2]) > dd_max) {
    out.reason =
        Printf("the climb cannot be held at %.3g m/s: it needs delta_d = %.3g deg, beyond the wrist's %.3g deg",
               q.speed, z[2] * 180.0 / M_PI, dd_max * 180.0 / M_PI);
  } else if (std::abs(z[1]) > m.propeller().max_speed) {
    out.reason = Printf("the speed needs n = %.3g rev/s, beyond propeller.max_speed = %.3g rev/s", z[1],
                        m.propeller().max_speed);
  }
  out.ok = out.reason.empty();
  out.pitch = z[0];
  out.angle_of_attack = alpha;
  out.prop_speed = z[1];
  out.delta_d = z[2];
  out.x = TrimState(q.speed, q.climb, z[0], z[1]);
  out.u = TrimInput(z[2], z[1]);
  out.thrust = CalcPropeller(m, z[1], out.x.segment<3>(kXu).dot(ThrustAxisBody({z[2], 0.0}))).thrust;
  return out;
}

}  // namespace swan
