// Closed-form inverse kinematics and the exact three-term command (math.md §3.3, §3.4).
#include <algorithm>
#include <cmath>

#include "swan/common/angles.hpp"
#include "swan/common/rotation.hpp"
#include "swan/wrist/wrist.hpp"
#include "wrist/wrist_internal.hpp"

namespace swan {
namespace {

using wrist_internal::LegIk;
using wrist_internal::PolicyOk;
using wrist_internal::SolveLegs;
using wrist_internal::TiltMatrix;

constexpr int kBisectionSteps = 40;  // tilt resolution 2^-40 of the request, ≈ 1e-12 rad

// The policy plus the connected workspace: beyond tilt_reach_max() the legs can close again only
// on a disconnected, flipped patch (near ε = 180°), which is never a valid command.
bool Accept(const WristModel& m, const LegIk& leg, double tilt) { return PolicyOk(leg) && tilt <= m.tilt_reach_max(); }

// Orientation Tilt(a, ε)·Rz(σ) with (cos a, sin a) and the Rz(σ) factor fixed; only ε varies.
struct TiltRay {
  double c_a, s_a;
  Mat3 R_sigma;
  Mat3 At(double eps) const { return TiltMatrix(c_a, s_a, std::cos(eps), std::sin(eps)) * R_sigma; }
};

// Largest ε' ∈ [0, eps] along the ray that meets the policy (math.md §3.3: bisection on ε, never
// clamp the acos). Returns false when even ε' = 0 fails (impossible for a built model).
bool ScaleBack(const WristModel& m, const TiltRay& ray, double eps, LegIk& leg, double* eps_used) {
  SolveLegs(m, ray.At(0.0), leg);
  if (!Accept(m, leg, 0.0)) return false;
  LegIk trial;
  double lo = 0.0, hi = eps;
  for (int it = 0; it < kBisectionSteps; ++it) {
    const double mid = 0.5 * (lo + hi);
    SolveLegs(m, ray.At(mid), trial);
    if (Accept(m, trial, mid)) {
      lo = mid;
      leg = trial;
    } else {
      hi = mid;
    }
  }
  *eps_used = lo;
  return true;
}

// θ_i from cos/sin, unwrapped to the representative nearest ref_i.
Vec3 Angles(const LegIk& leg, const Vec3& ref) {
  Vec3 th;
  for (int i = 0; i < 3; ++i) th[i] = UnwrapNear(std::atan2(leg.sin_theta[i], leg.cos_theta[i]), ref[i]);
  return th;
}

}  // namespace

IkResult SolveIk(const WristModel& m, const Mat3& R_sp, const Vec3* prev_theta) {
  IkResult out;
  const Vec3& ref = prev_theta ? *prev_theta : m.theta_home();
  if (!R_sp.allFinite()) {
    out.theta = ref;
    out.status = IkStatus::kUnreachable;
    return out;
  }
  LegIk leg;
  SolveLegs(m, R_sp, leg);
  const double tilt = std::atan2(std::sqrt(R_sp(0, 2) * R_sp(0, 2) + R_sp(1, 2) * R_sp(1, 2)), R_sp(2, 2));
  if (Accept(m, leg, tilt)) {
    out.theta = Angles(leg, ref);
    out.tilt = tilt;
    return out;
  }
  // Shrink the tilt along the same azimuth, keeping the torsion: R = Tilt(a, ε) Rz(σ).
  const TiltTorsionAngles tt = ToTiltTorsion(R_sp);
  const TiltRay ray{std::cos(tt.azimuth), std::sin(tt.azimuth), Rz(tt.torsion)};
  double eps_used = 0.0;
  if (!ScaleBack(m, ray, tt.tilt, leg, &eps_used)) {
    out.theta = ref;
    out.status = IkStatus::kUnreachable;
    return out;
  }
  out.theta = Angles(leg, ref);
  out.tilt = eps_used;
  out.status = IkStatus::kScaledBack;
  return out;
}

ThrustAxisTrig PrepareThrustAxis(const Deflection& d) {
  ThrustAxisTrig a;
  if (!std::isfinite(d.delta_d) || !std::isfinite(d.delta_r)) {
    a.finite = false;
    return a;
  }
  // t_s = (sin δd, cos δd sin δr, cos δd cos δr) = (sin ε cos a, sin ε sin a, cos ε) (math.md §1.4).
  const double sd = std::sin(d.delta_d), cd = std::cos(d.delta_d);
  const double tx = sd, ty = cd * std::sin(d.delta_r), tz = cd * std::cos(d.delta_r);
  a.s_e = std::sqrt(tx * tx + ty * ty);
  a.c_e = tz;
  a.c_a = a.s_e > 0.0 ? tx / a.s_e : 1.0;
  a.s_a = a.s_e > 0.0 ? ty / a.s_e : 0.0;
  a.tilt = std::atan2(a.s_e, a.c_e);
  return a;
}

IkResult SolveThrustIk(const WristModel& m, const Deflection& d, double duct_angle, double roll,
                       const Vec3* prev_theta) {
  return SolvePreparedThrustIk(m, PrepareThrustAxis(d), duct_angle, roll, prev_theta);
}

IkResult SolvePreparedThrustIk(const WristModel& m, const ThrustAxisTrig& axis, double duct_angle, double roll,
                               const Vec3* prev_theta, ThrustIkCarry* carry) {
  IkResult out;
  if (!axis.finite || !std::isfinite(duct_angle) || !std::isfinite(roll)) {
    out.theta = prev_theta ? *prev_theta : m.theta_home();
    out.status = IkStatus::kUnreachable;
    if (carry) carry->valid = false;
    return out;
  }
  const bool carried = carry && carry->CanCarry() && std::abs(duct_angle - carry->duct_angle) <= kSmallAngle;
  const double c_a = axis.c_a, s_a = axis.s_a, c_e = axis.c_e, s_e = axis.s_e, tilt = axis.tilt;
  // math.md §3.4 (D2): orientation term at the relative azimuth b = a_L − σ, then + σ − ϑ.
  double c_s, s_s;
  if (carried) {  // σ moved by a small step since the last call: angle addition
    c_s = carry->cos_duct;
    s_s = carry->sin_duct;
    AddSmallAngle(duct_angle - carry->duct_angle, c_s, s_s);
  } else {
    c_s = std::cos(duct_angle);
    s_s = std::sin(duct_angle);
  }
  const double c_b = c_a * c_s + s_a * s_s, s_b = s_a * c_s - c_a * s_s;
  LegIk leg;
  SolveLegs(m, TiltMatrix(c_b, s_b, c_e, s_e), leg);
  out.tilt = tilt;
  if (!Accept(m, leg, tilt)) {
    const TiltRay ray{c_b, s_b, Mat3::Identity()};
    double eps_used = 0.0;
    if (carry) carry->valid = false;
    if (!ScaleBack(m, ray, tilt, leg, &eps_used)) {
      out.theta = prev_theta ? *prev_theta : m.theta_home();
      out.status = IkStatus::kUnreachable;
      return out;
    }
    out.tilt = eps_used;
    out.status = IkStatus::kScaledBack;
  }
  // The orientation term stays within ±π of θ_home over the whole workspace (its wobble is below
  // 80° peak for 45°/90°), so taking it near θ_home makes θ multi-turn through σ alone.
  const double common = duct_angle - roll;
  const bool carry_legs = carried && out.status == IkStatus::kOk;
  for (int i = 0; i < 3; ++i) {
    const double ct = leg.cos_theta[i], st = leg.sin_theta[i];
    double orient = 0.0;
    bool done = false;
    double turn = 0.0;  // from the last call's (cos, sin) to this one
    if (carry_legs && SmallTurn(carry->cos_orient[i], carry->sin_orient[i], ct, st, &turn)) {
      orient = carry->orient[i] + turn;
      done = true;
    }
    if (!done) orient = UnwrapNear(std::atan2(st, ct), m.theta_home()[i]);
    double th = orient + common;
    if (prev_theta) th = UnwrapNear(th, (*prev_theta)[i]);
    out.theta[i] = th;
    if (carry) {
      carry->orient[i] = orient;
      carry->cos_orient[i] = ct;
      carry->sin_orient[i] = st;
    }
  }
  if (carry) {
    carry->duct_angle = duct_angle;
    carry->cos_duct = c_s;
    carry->sin_duct = s_s;
    carry->Close(carry_legs, out.status == IkStatus::kOk);
  }
  return out;
}

Mat3 ThrustIkOrientation(const Deflection& d, double tilt_used, double duct_angle, double roll) {
  const TiltAzimuth ta = ToTiltAzimuth(d);
  return Rz(-roll) * TiltTorsion(ta.azimuth, tilt_used, duct_angle);
}

}  // namespace swan

namespace swan {

HeldJointDuct SolveDuctForHeldJoint(const WristModel& m, const Deflection& d, double roll, int leg, double theta_fixed,
                                    double sigma_guess) {
  HeldJointDuct out;
  if (leg < 0 || leg > 2 || !std::isfinite(theta_fixed) || !std::isfinite(sigma_guess) || !std::isfinite(roll)) {
    return out;
  }
  const ThrustAxisTrig axis = PrepareThrustAxis(d);
  const auto g = [&](double sigma, IkResult* ik) {
    *ik = SolvePreparedThrustIk(m, axis, sigma, roll);
    return ik->theta[leg] - theta_fixed;
  };
  // Without the periodic term the root is σ0 = θ_fixed − θ_home,leg + ϑ; the periodic term is
  // bounded by π (the orientation term stays within π of θ_home), so g changes sign on
  // [σ0 − 2π, σ0 + 2π]. Start from the guess when it lies in that bracket (continuity in time).
  const double sigma0 = theta_fixed - m.theta_home()[leg] + roll;
  double lo = sigma0 - 2.0 * kPi, hi = sigma0 + 2.0 * kPi;
  IkResult ik;
  if (!(g(lo, &ik) < 0.0 && g(hi, &ik) > 0.0)) return out;
  double x0 = (sigma_guess > lo && sigma_guess < hi) ? sigma_guess : sigma0;
  double g0 = g(x0, &ik);
  double x1 = x0 - g0;  // dθ_leg/dσ ≈ 1
  constexpr double kTol = 1e-12;
  for (out.iterations = 1; out.iterations <= 60; ++out.iterations) {
    if (g0 < 0.0)
      lo = x0;
    else
      hi = x0;
    if (std::abs(g0) <= kTol) break;
    if (!(x1 > lo && x1 < hi)) x1 = 0.5 * (lo + hi);  // keep the secant inside the bracket
    const double g1 = g(x1, &ik);
    const double slope = (g1 - g0) / (x1 - x0);
    x0 = x1;
    g0 = g1;
    x1 = (slope > 0.0 && std::isfinite(slope)) ? x0 - g0 / slope : 0.5 * (lo + hi);
  }
  // `ik` is the IK at x0: its last evaluation.
  out.duct_angle = x0;
  out.theta = ik.theta;
  out.residual = g0;
  out.ok = std::abs(g0) <= 1e-9 && ik.status == IkStatus::kOk;
  return out;
}

HeldReachableSet ComputeHeldReachableSet(const WristModel& m, int leg, double theta_held, double roll,
                                         double tilt_search) {
  HeldReachableSet r;
  if (leg < 0 || leg > 2 || !(tilt_search > 0.0)) return r;
  r.leg = leg;
  r.theta_held = theta_held;
  r.roll = roll;
  r.tilt_search = tilt_search;
  const double guess = theta_held - m.theta_home()[leg] + roll;
  const auto ok = [&](double azimuth, double tilt) {
    return SolveDuctForHeldJoint(m, ToDeflection({tilt, azimuth}), roll, leg, theta_held, guess).ok;
  };
  r.tilt_min_over_azimuths = tilt_search;
  for (int j = 0; j < HeldReachableSet::kAzimuths; ++j) {
    const double a = 2.0 * kPi * j / HeldReachableSet::kAzimuths;
    double lo = 0.0, hi = tilt_search;
    if (ok(a, hi)) {
      lo = hi;
    } else {
      while (hi - lo > 1e-6) {
        const double mid = 0.5 * (lo + hi);
        (ok(a, mid) ? lo : hi) = mid;
      }
    }
    r.tilt_max[static_cast<std::size_t>(j)] = lo;
    r.tilt_min_over_azimuths = std::min(r.tilt_min_over_azimuths, lo);
    r.tilt_max_over_azimuths = std::max(r.tilt_max_over_azimuths, lo);
  }
  return r;
}

}  // namespace swan
