// Forward kinematics: Newton on SO(3) with warm start, working-mode test, continuation fallback
// (math.md §3.7), and the multi-turn duct angle (math.md §3.4 lemma).
#include <algorithm>
#include <cmath>

#include "swan/wrist/wrist.hpp"
#include "wrist/wrist_internal.hpp"

namespace swan {
namespace {

using wrist_internal::LegAxis;

constexpr int kMaxNewton = 30;
constexpr double kResidualTol = 1e-13;
constexpr double kMinParallelIndex = 1e-6;  // |det Â| below this: Newton step refused
constexpr double kMaxStep = 0.5;            // [rad] step clamp, inactive near convergence
constexpr int kContinuationSteps = 20;

using Legs = std::array<Vec3, 3>;  // w_i(θ_i) in {s}

Legs ProximalAxes(const WristModel& m, const Vec3& theta) {
  Legs w;
  for (int i = 0; i < 3; ++i) w[static_cast<std::size_t>(i)] = ProximalAxis(m, theta[i]);
  return w;
}

// Joint common mode c̄ = q_1 + mean(wrap_π(q − q_1)), q = θ − θ_home, NOT wrapped (multi-turn).
double CommonMode(const WristModel& m, const Vec3& theta) {
  const Vec3 q = theta - m.theta_home();
  return q[0] + (WrapPi(q[1] - q[0]) + WrapPi(q[2] - q[0])) / 3.0;
}

Quat RzQuat(double c) { return Quat(std::cos(0.5 * c), 0.0, 0.0, std::sin(0.5 * c)); }

// One evaluation of the closure at R: the rows w_i × v_i of A, the B_ii and the residuals.
// Newton's last evaluation is reused by the mode check and the Jacobian.
struct LegEval {
  Mat3 R;
  Vec3 rows[3];  // row i of A
  Vec3 b;        // B_ii = (e_z × w_i)·v_i
  Vec3 f;        // f_i = w_i·v_i − cos α2
  double max_f;
};

void EvalLegs(const WristModel& m, const Legs& w, const Mat3& R, LegEval& e) {
  e.R = R;
  const double c2 = m.cos_a2();
  e.max_f = 0.0;
  for (int i = 0; i < 3; ++i) {
    const Vec3 v = LegAxis(m, i, e.R);
    const Vec3& wi = w[static_cast<std::size_t>(i)];
    e.f[i] = wi.dot(v) - c2;
    e.max_f = std::max(e.max_f, std::fabs(e.f[i]));
    e.rows[i] = wi.cross(v);
    e.b[i] = wi.x() * v.y() - wi.y() * v.x();
  }
}

// A⁻¹ = (a2 × a3, a3 × a1, a1 × a2) / det A from the rows a_i of A: the Newton step and J⁻¹.
struct Adjugate {
  Vec3 col[3];
  double det;
};
inline Adjugate AdjugateOfRows(const Vec3 (&a)[3]) {
  Adjugate r{{a[1].cross(a[2]), a[2].cross(a[0]), a[0].cross(a[1])}, 0.0};
  r.det = a[0].dot(r.col[0]);
  return r;
}

// Working mode: the signs of B_ii and det A as at home, and the tilt within the reach.
bool ModeOk(const WristModel& m, const LegEval& e) {
  for (int i = 0; i < 3; ++i) {
    if (!(e.b[i] * m.home_b_sign() > 0.0)) return false;
  }
  if (!(e.rows[0].dot(e.rows[1].cross(e.rows[2])) * m.home_det_sign() > 0.0)) return false;
  return e.R(2, 2) >= m.fk_min_cos_tilt();  // tilt within the reach + 1°
}

bool ModeOk(const WristModel& m, const Legs& w, const Mat3& R) {
  LegEval e;
  EvalLegs(m, w, R, e);
  return ModeOk(m, e);
}

// Newton on f_i(R) = w_i·R v_i⁰ − cos α2 with the left update R ← exp([δ]×) R, ∂f/∂δ = −A, so
// δ = A⁻¹ f (math.md §3.7). The rotation is carried as a unit quaternion (first-order retraction,
// which keeps the quadratic convergence). Returns true when converged AND in the working mode.
bool Newton(const WristModel& m, const Legs& w, Quat& q, int* iterations, double* residual, LegEval& e,
            Vec3* correction = nullptr) {
  for (int it = 0; it <= kMaxNewton; ++it) {
    EvalLegs(m, w, q.toRotationMatrix(), e);
    *residual = e.max_f;
    if (e.max_f < kResidualTol) return ModeOk(m, e);
    if (it == kMaxNewton || !std::isfinite(e.max_f)) return false;
    const Adjugate adj = AdjugateOfRows(e.rows);
    const double norms = e.rows[0].squaredNorm() * e.rows[1].squaredNorm() * e.rows[2].squaredNorm();
    if (!(std::fabs(adj.det) >= kMinParallelIndex * std::sqrt(norms))) return false;
    Vec3 delta = (e.f[0] * adj.col[0] + e.f[1] * adj.col[1] + e.f[2] * adj.col[2]) / adj.det;
    const double n = delta.norm();
    if (n > kMaxStep) delta *= kMaxStep / n;
    const Quat dq(1.0, 0.5 * delta.x(), 0.5 * delta.y(), 0.5 * delta.z());
    q = dq * q;
    q.normalize();
    if (correction) *correction += delta;
    ++*iterations;
  }
  return false;
}

// J = B⁻¹A and, in closed form, J⁻¹ = A⁻¹B, from the evaluation at the solution (the same J as
// wrist_internal::JacobianFromAxes).
void FillJacobian(const LegEval& e, FkResult& out) {
  const Adjugate adj = AdjugateOfRows(e.rows);
  for (int i = 0; i < 3; ++i) {
    out.jacobian.row(i) = e.rows[i].transpose() / e.b[i];
    out.jacobian_inverse.col(i) = adj.col[i] * (e.b[i] / adj.det);
  }
  out.jacobian_det = adj.det / (e.b[0] * e.b[1] * e.b[2]);
}

// Newton from the guess (if any), then the cold start, then continuation; the pose part of SolveFk.
FkResult SolveFkFrom(const WristModel& m, const Vec3& theta, const Quat* q_guess, const Legs* axes = nullptr) {
  FkResult out;
  if (!theta.allFinite()) {
    out.status = FkStatus::kNotConverged;
    out.residual = INFINITY;
    return out;
  }
  const Legs w = axes ? *axes : ProximalAxes(m, theta);
  int iterations = 0;
  double residual = INFINITY;
  bool ok = false;
  Quat q;
  LegEval e;
  const bool has_guess = q_guess && q_guess->coeffs().allFinite() && q_guess->squaredNorm() > 0.0;
  if (has_guess) {
    q = q_guess->normalized();
    out.correction.setZero();
    ok = Newton(m, w, q, &iterations, &residual, e, &out.correction);
    if (!ok) out.correction.setZero();
  }
  const double c_bar = ok ? 0.0 : CommonMode(m, theta);  // needed by the fallbacks only
  if (!ok) {
    // Cold start: exact whenever the platform is untilted (common-mode lemma).
    q = RzQuat(c_bar);
    ok = Newton(m, w, q, &iterations, &residual, e);
  }
  if (!ok) {
    // Continuation from the home pose rotated by c̄; per-leg 2π copies are the same geometry.
    const Vec3 base = m.theta_home() + Vec3::Constant(c_bar);
    Vec3 dq;
    for (int i = 0; i < 3; ++i) dq[i] = WrapPi(theta[i] - base[i]);
    q = RzQuat(c_bar);
    ok = true;
    for (int k = 1; k <= kContinuationSteps && ok; ++k) {
      const Vec3 th_k = base + (static_cast<double>(k) / kContinuationSteps) * dq;
      ok = Newton(m, ProximalAxes(m, th_k), q, &iterations, &residual, e);
    }
    if (ok) {
      out.status = FkStatus::kRecovered;
    } else {
      out.status = FkStatus::kNotConverged;
      q = has_guess ? *q_guess : RzQuat(c_bar);
      q.normalize();
    }
  }
  out.q_sp = q;
  out.iterations = iterations;
  if (ok) {
    // The continuation's last evaluation is at θ up to 2π copies per leg, the same axes w.
    out.R_sp = e.R;
    FillJacobian(e, out);
  } else {
    out.R_sp = q.toRotationMatrix();
  }
  // Converged: the last Newton residual (the continuation's last step uses θ itself up to 2π
  // copies per leg). Otherwise the residual of the returned guess.
  out.residual = ok ? residual : ClosureResidual(m, theta, out.R_sp).cwiseAbs().maxCoeff();
  return out;
}

}  // namespace

FkResult SolveFk(const WristModel& m, const Vec3& theta, const Mat3* R_guess) {
  const bool use_guess = R_guess && R_guess->allFinite();
  const Quat q = use_guess ? Quat(*R_guess) : Quat::Identity();
  FkResult out = SolveFkFrom(m, theta, use_guess ? &q : nullptr);
  out.deflection = FkDeflection(out.R_sp);
  out.duct_angle = FkDuctAngle(m, theta, out.R_sp);
  return out;
}

FkResult SolveFkPose(const WristModel& m, const Vec3& theta, const Quat& q_guess) {
  return SolveFkFrom(m, theta, &q_guess);
}

FkResult SolveFkPose(const WristModel& m, const Vec3& theta, const Vec3& cos_theta, const Vec3& sin_theta,
                     const Quat& q_guess) {
  Legs w;
  for (int i = 0; i < 3; ++i) {
    w[static_cast<std::size_t>(i)] = Vec3(m.sin_a1() * cos_theta[i], m.sin_a1() * sin_theta[i], m.cos_a1());
  }
  return SolveFkFrom(m, theta, &q_guess, &w);
}

Vec3 FkThrustAxisBody(const Mat3& R_sp) {
  const Vec3 t_s = R_sp.col(2);
  return {t_s.z(), t_s.x(), t_s.y()};  // t_b = R_bs t_s
}

Deflection FkDeflection(const Mat3& R_sp) { return DeflectionFromAxisBody(FkThrustAxisBody(R_sp)); }

double FkDuctAngle(const WristModel& m, const Vec3& theta, const Mat3& R_sp) {
  // Multi-turn duct angle: σ(R) is known mod 2π; c̄ tracks σ within the wobble of the mean
  // orientation term (< 11° for 45°/90°), so the representative nearest c̄ is the continuous one,
  // and adding c to all θ_i adds exactly c to both c̄ and σ.
  const double sigma_R = std::atan2(R_sp(1, 0) - R_sp(0, 1), R_sp(0, 0) + R_sp(1, 1));
  return UnwrapNear(sigma_R, CommonMode(m, theta));
}

bool IsWorkingMode(const WristModel& m, const Vec3& theta, const Mat3& R_sp) {
  return ModeOk(m, ProximalAxes(m, theta), R_sp);
}

Vec3 ClosureResidual(const WristModel& m, const Vec3& theta, const Mat3& R_sp) {
  Vec3 g;
  for (int i = 0; i < 3; ++i) g[i] = ProximalAxis(m, theta[i]).dot(LegAxis(m, i, R_sp)) - m.cos_a2();
  return g;
}

}  // namespace swan
