// The plant's hot path: hull derivative, drives, wrist loads, propeller, StepPlant, Measure.
// No allocation, no exceptions (fixed-size Eigen only).
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "swan/common/angles.hpp"
#include "swan/plant/plant.hpp"
#include "swan/wrist/thrust.hpp"
#include "drive_internal.hpp"

namespace swan {
namespace {

inline double Sgn(double x) { return (x > 0.0) - (x < 0.0); }

// Keeps a converged FK in the state: the warm start of the next FK, and the Jacobian inverse the
// next step couples the drives with (the same criterion for "singular" as before: |det J| ≤ 1e-9).
void CacheWrist(const FkResult& fk, PlantState& s) {
  s.R_sp = fk.R_sp;
  s.q_sp = fk.q_sp;
  const double det = fk.jacobian_det;
  s.wrist_singular = !(std::isfinite(det) && std::abs(det) > 1e-9);
  s.J_inv = s.wrist_singular ? Mat3::Zero() : fk.jacobian_inverse;
}

/// Joint rates θ̇_i = ω_m,i / i_g of the three drives [rad/s].
inline Vec3 JointRates(const PlantState& s, double gear) {
  return Vec3(s.motor[0].speed, s.motor[1].speed, s.motor[2].speed) / gear;
}

/// Body vector from a wrist-frame vector: (v_bx, v_by, v_bz) = (v_sz, v_sx, v_sy). math.md §1.4.
inline Vec3 BodyFromWrist(const Vec3& v_s) { return {v_s.z(), v_s.x(), v_s.y()}; }

// ---- joint trigonometry ------------------------------------------------------------------------
// Brings cos θ_i, sin θ_i of the state to its current θ: by the angle-addition formula over the
// increment since they were last valid (θ_new − θ_old is exact when the increment is small), or
// directly when the increment is large, the cache belongs to another θ, or kCarryRefresh steps of
// rounding have accumulated. Either way they agree with std::cos/std::sin of θ to 1e-14 (tested).
void UpdateJointTrig(PlantState& s) {
  const Vec3 d = s.theta - s.trig_theta;  // NaN when never set
  const bool direct = !(d.cwiseAbs().maxCoeff() <= kSmallAngle) || ++s.trig_age >= kCarryRefresh;
  if (direct) {
    for (int k = 0; k < 3; ++k) {
      s.cos_theta[k] = std::cos(s.theta[k]);
      s.sin_theta[k] = std::sin(s.theta[k]);
    }
    s.trig_age = 0;
  } else {
    for (int k = 0; k < 3; ++k) AddSmallAngle(d[k], s.cos_theta[k], s.sin_theta[k]);
  }
  s.trig_theta = s.theta;
}

/// Angular momentum about O of the moving frame, in {s}: I_s ω_s with ω_s = J⁻¹ θ̇ and the
/// axisymmetric I_s = I_t 1 + (I_a − I_t) t tᵀ (as CalcWristLoads).
inline Vec3 FrameMomentum(const DuctParams& d, const Mat3& J_inv, const Vec3& t_s, const Vec3& theta_rate) {
  const Vec3 w = J_inv * theta_rate;
  return d.inertia_transverse * w + (d.inertia_axial - d.inertia_transverse) * t_s.dot(w) * t_s;
}

// ---- random numbers (portable: splitmix64 + Marsaglia polar) -------------------------------------
inline std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
inline double UniformSymmetric(std::uint64_t& state) {  // [−1, 1)
  return static_cast<double>(SplitMix64(state) >> 11) * 0x1.0p-52 - 1.0;
}
// Standard normal pairs by Marsaglia's polar method: exact like Box–Muller, without its sine and
// cosine (a point of the unit disc is accepted with probability π/4).
double Gaussian(PlantState& s) {
  if (s.rng_has_spare) {
    s.rng_has_spare = false;
    return s.rng_spare;
  }
  double u, v, r2;
  do {
    u = UniformSymmetric(s.rng_state);
    v = UniformSymmetric(s.rng_state);
    r2 = u * u + v * v;
  } while (!(r2 < 1.0 && r2 > 0.0));
  const double f = std::sqrt(-2.0 * std::log(r2) / r2);
  s.rng_spare = v * f;
  s.rng_has_spare = true;
  return u * f;
}

// ---- hull ---------------------------------------------------------------------------------------
struct HullVec {  // integration vector (p, q as 4 numbers, v, ω)
  Vec3 p;
  Eigen::Vector4d q;  // (w, x, y, z); unit only up to the integration error inside a step
  Vec3 v;
  Vec3 w;
};

inline Quat ToQuat(const Eigen::Vector4d& q) { return Quat(q[0], q[1], q[2], q[3]); }

// The hull's right-hand side (math.md §2); the one implementation behind CalcHullDerivative and
// both integrators. `current` says whether current_0 is non-zero: without a current the relative
// velocity is the velocity and the M_A ν̇_c term vanishes, which saves a third of the work.
HullVec HullRate(const PlantModel& m, const HullVec& x, const Vec6& tau_ext, const Vec3& current_0,
                 bool current) {
  const HullParams& h = m.hull();
  const Mat3 R_0b = ToQuat(x.q).toRotationMatrix();
  const Vec3& v = x.v;
  const Vec3& w = x.w;
  Vec3 v_c = Vec3::Zero();
  if (current) v_c = R_0b.transpose() * current_0;  // current in body axes
  const Vec3 v_r = v - v_c;

  // Coriolis–centripetal: rigid body on ν, added mass on ν_r (math.md §2, Fossen 2011 §10.3).
  Vec3 force = tau_ext.head<3>() - w.cross(h.mass * v);
  Vec3 moment = tau_ext.tail<3>() - w.cross((h.inertia + h.added_inertia).cwiseProduct(w));
  if (h.munk_moment) {
    const Vec3 p_a = h.added_mass.cwiseProduct(v_r);
    force -= w.cross(p_a);
    moment -= v_r.cross(p_a);
  }
  // M_A ν̇_c with ν̇_c = −ω × v_c for a current constant in {0}.
  if (current) force -= h.added_mass.cwiseProduct(w.cross(v_c));

  // Quadratic damping on the relative velocity; roll linear + quadratic.
  force -= Vec3(h.d2x * v_r.x() * std::abs(v_r.x()), h.d2y * v_r.y() * std::abs(v_r.y()),
                h.d2z * v_r.z() * std::abs(v_r.z()));
  moment -= Vec3(h.roll_damping_linear * w.x() + h.roll_damping_quadratic * w.x() * std::abs(w.x()),
                 h.rotational_damping_quadratic * w.y() * std::abs(w.y()),
                 h.rotational_damping_quadratic * w.z() * std::abs(w.z()));

  // Restoring: weight at G, buoyancy at r_B = (0, Y_c, 0); k_b = world up in {b}.
  const Vec3 k_b = R_0b.row(1).transpose();
  force += (m.buoyancy() - m.weight()) * k_b;
  moment += Vec3(0.0, h.metacentric_height, 0.0).cross(m.buoyancy() * k_b);

  const Vec6& m_inv = m.mass_inverse_diagonal();  // M is diagonal (plant_model.cpp)
  HullVec d;
  d.v = m_inv.head<3>().cwiseProduct(force);
  d.w = m_inv.tail<3>().cwiseProduct(moment);
  d.p = R_0b * v;
  const Eigen::Vector4d& q = x.q;  // q̇ = ½ q ⊗ (0, ω)
  d.q << -0.5 * (q[1] * w.x() + q[2] * w.y() + q[3] * w.z()),
      0.5 * (q[0] * w.x() + q[2] * w.z() - q[3] * w.y()),
      0.5 * (q[0] * w.y() + q[3] * w.x() - q[1] * w.z()),
      0.5 * (q[0] * w.z() + q[1] * w.y() - q[2] * w.x());
  return d;
}

inline HullVec Axpy(const HullVec& x, double a, const HullVec& d) {
  return {x.p + a * d.p, x.q + a * d.q, x.v + a * d.v, x.w + a * d.w};
}

void StepHull(const PlantModel& m, const Vec6& tau, const Vec3& current_0, PlantState& s) {
  const double dt = m.numerics().dt;
  const bool current = !current_0.isZero(0.0);
  HullVec x{s.p_0G, Eigen::Vector4d(s.q_0b.w(), s.q_0b.x(), s.q_0b.y(), s.q_0b.z()), s.v_b, s.w_b};
  if (m.numerics().hull_integrator == HullIntegrator::kRk4) {
    const HullVec k1 = HullRate(m, x, tau, current_0, current);
    const HullVec k2 = HullRate(m, Axpy(x, 0.5 * dt, k1), tau, current_0, current);
    const HullVec k3 = HullRate(m, Axpy(x, 0.5 * dt, k2), tau, current_0, current);
    const HullVec k4 = HullRate(m, Axpy(x, dt, k3), tau, current_0, current);
    const double h6 = dt / 6.0;
    s.p_0G = x.p + h6 * (k1.p + 2.0 * (k2.p + k3.p) + k4.p);
    s.q_0b = ToQuat(x.q + h6 * (k1.q + 2.0 * (k2.q + k3.q) + k4.q)).normalized();
    s.v_b = x.v + h6 * (k1.v + 2.0 * (k2.v + k3.v) + k4.v);
    s.w_b = x.w + h6 * (k1.w + 2.0 * (k2.w + k3.w) + k4.w);
  } else if (m.numerics().hull_integrator == HullIntegrator::kRk2) {
    // Explicit midpoint: the rate at the half step carries the whole step.
    const HullVec k1 = HullRate(m, x, tau, current_0, current);
    const HullVec k2 = HullRate(m, Axpy(x, 0.5 * dt, k1), tau, current_0, current);
    s.p_0G = x.p + dt * k2.p;
    s.q_0b = ToQuat(x.q + dt * k2.q).normalized();
    s.v_b = x.v + dt * k2.v;
    s.w_b = x.w + dt * k2.w;
  } else {
    // Semi-implicit Euler: velocities first, then pose with the new velocities.
    const HullVec k = HullRate(m, x, tau, current_0, current);
    s.v_b = x.v + dt * k.v;
    s.w_b = x.w + dt * k.w;
    const Vec3& w = s.w_b;
    const double angle = w.norm() * dt;
    const Quat dq = angle > 0.0 ? Quat(Eigen::AngleAxisd(angle, w / w.norm())) : Quat::Identity();
    s.q_0b = (s.q_0b * dq).normalized();
    s.p_0G = x.p + dt * (s.q_0b * s.v_b);
  }
}

// ---- drives -----------------------------------------------------------------------------------

/// Integrates (i, ω, θ_m) over h with constant (u, d); returns Δθ_m.
double IntegrateDrive(const PlantModel& m, double u, double d, MotorState& s) {
  const MotorIntegrator integrator = m.numerics().motor_integrator;
  if (integrator == MotorIntegrator::kExact) {
    const DriveDiscretisation& z = m.drive_discretisation();
    const double i = s.current, w = s.speed;
    s.current = z.phi(0, 0) * i + z.phi(0, 1) * w + z.gamma(0, 0) * u + z.gamma(0, 1) * d;
    s.speed = z.phi(1, 0) * i + z.phi(1, 1) * w + z.gamma(1, 0) * u + z.gamma(1, 1) * d;
    return z.phi(2, 0) * i + z.phi(2, 1) * w + z.gamma(2, 0) * u + z.gamma(2, 1) * d;
  }
  const internal::DriveIncrement x =
      internal::ExplicitDriveStep(m.drives(), integrator, m.motor_step(), s.current, s.speed, u, d);
  s.current = x.current;
  s.speed = x.speed;
  return x.angle;
}

/// Electrical part alone while the shaft is stuck (ω ≡ 0).
void IntegrateStuckCurrent(const PlantModel& m, double u, MotorState& s) {
  const MotorIntegrator integrator = m.numerics().motor_integrator;
  if (integrator == MotorIntegrator::kExact) {
    s.current = m.drive_discretisation().stuck_a * s.current + m.drive_discretisation().stuck_b * u;
  } else {
    s.current = internal::ExplicitStuckCurrent(m.drives(), integrator, m.motor_step(), s.current, u);
  }
}

/// A drive sub-step in which the friction phase changes: the shaft comes to rest, reverses or
/// breaks away. The sub-step is split in units of h / 2^K (K = kDriveEventLevels); each phase is
/// marched with the pieces h, h/2, h/4, ... of the integrator's own map that fit in the time left,
/// taking a piece only when the phase still holds at its end (a bisection), so the switch is
/// located to one unit, where the next phase starts. Phases: stuck (ω ≡ 0 while |K_m i − τ_load| ≤ M_s), or slipping in
/// direction `dir` against M_c until ω changes sign. Starts from the state at the sub-step start.
double StepDriveWithSwitches(const PlantModel& m, double u, double load, bool stuck, double dir,
                             MotorState& s, double* friction_out) {
  constexpr std::uint32_t kUnits = 1u << kDriveEventLevels;
  constexpr int kMaxPhases = 4;  // after three switches the 4th phase runs to the end unchecked
  const DriveParams& p = m.drives();
  const std::array<DrivePiece, kDriveEventLevels + 1>& pieces = m.drive_discretisation().piece;
  const double m_c = p.coulomb_friction, m_s = m.static_friction();
  double i = s.current, w = s.speed, dtheta = 0.0;
  std::uint32_t left = kUnits;
  for (int phase = 1; left > 0; ++phase) {
    const bool check = phase < kMaxPhases;
    const double d = m_c * dir + load;
    std::uint32_t done = 0;
    for (int j = 0; j <= kDriveEventLevels; ++j) {
      const std::uint32_t size = kUnits >> j;
      if (done + size > left) continue;
      const DrivePiece& pc = pieces[static_cast<std::size_t>(j)];
      if (stuck) {
        const double i1 = pc.stuck_a * i + pc.stuck_b * u;
        if (check && std::abs(p.k_m * i1 - load) > m_s) continue;  // broke away within the piece
        i = i1;
      } else {
        const double w1 = pc.map(1, 0) * i + pc.map(1, 1) * w + pc.map(1, 2) * u + pc.map(1, 3) * d;
        if (check && Sgn(w1) == -dir) continue;  // came to rest within the piece
        dtheta += pc.map(2, 0) * i + pc.map(2, 1) * w + pc.map(2, 2) * u + pc.map(2, 3) * d;
        i = pc.map(0, 0) * i + pc.map(0, 1) * w + pc.map(0, 2) * u + pc.map(0, 3) * d;
        w = w1;
      }
      done += size;
    }
    left -= done;
    if (left == 0) break;
    // The phase ends within the next unit.
    const double tau_a = p.k_m * i - load;  // ω = 0 at the switch
    w = 0.0;
    if (!stuck && std::abs(tau_a) <= m_s) {
      stuck = true;  // rest: the friction holds
    } else {
      stuck = false;  // break-away, or a reversal the drive torque forces through the stop
      dir = Sgn(tau_a);
    }
  }
  if (!stuck && Sgn(w) == -dir) {  // only in an unchecked phase: friction cannot reverse a motion
    w = 0.0;
    stuck = true;
  }
  s.current = i;
  s.speed = w;
  s.stuck = stuck;
  if (friction_out) *friction_out = stuck ? p.k_m * i - load : m_c * dir;
  return dtheta;
}

}  // namespace

// ---- public building blocks -----------------------------------------------------------------

HullDerivative CalcHullDerivative(const PlantModel& m, const HullState& x, const Vec6& tau_ext,
                                  const Vec3& current_0) {
  const HullVec hv{x.p_0G, Eigen::Vector4d(x.q_0b.w(), x.q_0b.x(), x.q_0b.y(), x.q_0b.z()), x.v_b, x.w_b};
  const HullVec d = HullRate(m, hv, tau_ext, current_0, !current_0.isZero(0.0));
  HullDerivative out;
  out.p_dot = d.p;
  out.q_dot = d.q;
  out.nu_dot << d.v, d.w;
  return out;
}

Vec3 CalcCurrentProfile(std::span<const Vec4> rows, double y) {
  if (rows.empty()) return Vec3::Zero();
  if (!(y > rows.front()[0])) return rows.front().tail<3>();
  if (!(y < rows.back()[0])) return rows.back().tail<3>();
  // First row above y (exists and is not the first, by the two tests above).
  const auto hi = std::upper_bound(rows.begin(), rows.end(), y,
                                   [](double value, const Vec4& row) { return value < row[0]; });
  const Vec4& b = *hi;
  const Vec4& a = *(hi - 1);
  const double f = (y - a[0]) / (b[0] - a[0]);
  return a.tail<3>() + f * (b.tail<3>() - a.tail<3>());
}

double CalcHullKineticEnergy(const PlantModel& m, const Vec3& v_b, const Vec3& w_b) {
  Vec6 nu;
  nu << v_b, w_b;
  return 0.5 * nu.dot(m.mass_matrix() * nu);
}

WristLoads CalcWristLoads(const PlantModel& m, const Mat3& R_sp, const Mat3& J_inv,
                          const Vec3& theta_rate, const Vec3& theta_accel) {
  const DuctParams& d = m.duct();
  WristLoads L;
  const Vec3 t_s = R_sp.col(2);
  L.omega_s = J_inv * theta_rate;
  const Vec3 omega_dot = J_inv * theta_accel;
  L.duct_rate = t_s.dot(L.omega_s);
  L.duct_torque = -d.k_d * L.duct_rate * std::abs(L.duct_rate);  // math.md §4.2
  // I_s = I_t 1 + (I_a − I_t) t tᵀ (axisymmetric moving frame).
  const double di = d.inertia_axial - d.inertia_transverse;
  const Vec3 Iw = d.inertia_transverse * L.omega_s + di * t_s.dot(L.omega_s) * t_s;
  const Vec3 Iwd = d.inertia_transverse * omega_dot + di * t_s.dot(omega_dot) * t_s;
  L.moment_s = Iwd + L.omega_s.cross(Iw) - L.duct_torque * t_s;
  L.joint_torque = J_inv.transpose() * L.moment_s;  // τ = J⁻ᵀ m, math.md §3.5
  L.shaft_torque = L.joint_torque / (m.drives().gear_ratio * m.drives().gear_efficiency);
  return L;
}

double StepDrive(const PlantModel& m, double u, double load_shaft, MotorState& s,
                 double* friction_out) {
  const DriveParams& p = m.drives();
  const double m_c = p.coulomb_friction, m_s = m.static_friction();
  const double tau_a = p.k_m * s.current - p.viscous_friction * s.speed - load_shaft;
  double dir, tau_f;
  const bool in_band = std::abs(s.speed) < m.stick_band();  // a user's Karnopp band, math.md §5
  if (m_s > 0.0 && (s.speed == 0.0 || in_band)) {
    if (std::abs(tau_a) <= m_s) {  // at rest and held
      const double i0 = s.current;
      s.speed = 0.0;
      s.stuck = true;
      IntegrateStuckCurrent(m, u, s);
      if (std::abs(p.k_m * s.current - load_shaft) > m_s) {  // breaks away inside the sub-step
        s.current = i0;
        return StepDriveWithSwitches(m, u, load_shaft, true, 0.0, s, friction_out);
      }
      if (friction_out) *friction_out = tau_a;
      return 0.0;
    }
    dir = Sgn(tau_a);
    tau_f = (in_band ? m_s : m_c) * dir;
  } else {
    dir = Sgn(s.speed);
    tau_f = m_c * dir;
  }
  const double i0 = s.current, w0 = s.speed;
  const double dtheta = IntegrateDrive(m, u, tau_f + load_shaft, s);
  s.stuck = false;
  if (m_c > 0.0 && Sgn(s.speed) == -dir) {  // the speed reached zero inside the sub-step
    s.current = i0;
    s.speed = w0;
    return StepDriveWithSwitches(m, u, load_shaft, false, dir, s, friction_out);
  }
  if (friction_out) *friction_out = tau_f;
  return dtheta;
}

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

// ---- state, step, sensors -------------------------------------------------------------------

PlantState MakeInitialState(const PlantModel& m, const InitialConditions& ic) {
  PlantState s;
  s.p_0G = ic.p_0G;
  s.q_0b = Quat(RotationFromEuler({ic.heading, ic.pitch, ic.roll})).normalized();
  s.v_b = Vec3(ic.speed, 0.0, 0.0);
  s.theta = m.wrist().theta_home() + ic.motor_q;
  s.prop_speed = ic.prop_speed;
  for (MotorState& ms : s.motor) ms.stuck = m.drives().coulomb_friction > 0.0;
  const FkResult fk = SolveFk(m.wrist(), s.theta, nullptr);
  if (fk.status == FkStatus::kNotConverged) {
    throw std::invalid_argument("MakeInitialState: wrist FK failed for the initial joint angles");
  }
  CacheWrist(fk, s);
  s.rng_state = static_cast<std::uint64_t>(m.environment().seed) * 0x2545F4914F6CDD1DULL + 0x1234567ULL;
  return s;
}

StepStatus StepPlant(const PlantModel& m, const ActuatorCommand& cmd, PlantState& s, PlantOutputs* out) {
  if (!cmd.motor_voltage.allFinite() || !std::isfinite(cmd.prop_speed)) return StepStatus::kNonFinite;
  const PlantNumerics& num = m.numerics();
  const DriveParams& dp = m.drives();
  const PropellerParams& pp = m.propeller();
  const HullParams& hp = m.hull();
  const double dt = num.dt;
  StepStatus status = StepStatus::kOk;

  // Wrist at the step start (FK cache of s.theta) and its Jacobian, held over the step.
  const Mat3 R_sp = s.R_sp;
  const Vec3 theta_start = s.theta;
  const Vec3 t_s = R_sp.col(2);
  const Vec3 t_b = BodyFromWrist(t_s);
  const Mat3 J_inv = s.J_inv;  // cached with the FK at s.theta
  if (s.wrist_singular) status = StepStatus::kWristSingular;

  // Propeller speed: first-order lag (exact) then rate limit.
  const double n_target = std::clamp(cmd.prop_speed, -pp.max_speed, pp.max_speed);
  const double n_start = s.prop_speed;
  const double n_lag = n_target + (s.prop_speed - n_target) * m.prop_decay();
  s.prop_speed += std::clamp(n_lag - s.prop_speed, -pp.rate_limit * dt, pp.rate_limit * dt);

  // Water current in {0} used over this step (the depth profile at the step-start height).
  Vec3 current_0 = m.environment().current + s.current_variation;
  if (!m.environment().current_profile.empty()) {
    current_0 += CalcCurrentProfile(m.environment().current_profile, s.p_0G.y());
  }
  const Vec3 v_c_b = s.q_0b.conjugate() * current_0;
  // Thrust and torque averaged over the step's start and end speeds (trapezoidal in n).
  const double axial = (s.v_b - v_c_b).dot(t_b);
  const PropellerForces p0 = CalcPropeller(m, n_start, axial), p1 = CalcPropeller(m, s.prop_speed, axial);
  const PropellerForces prop{0.5 * (p0.thrust + p1.thrust), 0.5 * (p0.torque + p1.torque)};

  // Drives: sub-steps coupled through the wrist loads. The loads are held over a sub-step at the
  // joint rates predicted for its middle, θ̇ + ½ h θ̈ with the last sub-step's θ̈ (0 for a stuck
  // drive): the midpoint rule, second order in h, where the rates at the sub-step start gave first.
  Vec3 u;
  // Injected drive fault (docs/reliability.md): index of the failed drive, -1 when none acts.
  const int fault_k = (dp.fault_motor > 0 && s.t >= dp.fault_time) ? dp.fault_motor - 1 : -1;
  for (int k = 0; k < 3; ++k) {
    u[k] = std::clamp(cmd.motor_voltage[k], -dp.voltage_limit, dp.voltage_limit);
    if (k == fault_k && dp.fault_kind == DriveFault::kRunaway) u[k] = dp.voltage_limit;  // the amplifier ran away
    if (!cmd.drive_enabled[static_cast<std::size_t>(k)]) u[k] = 0.0;                  // power cut: winding shorted
  }
  const double h = m.motor_step();
  const double gear = dp.gear_ratio;
  const Vec3 rate_start = JointRates(s, gear);
  double duct_torque_sum = 0.0;
  WristLoads loads;
  Vec3 u_applied = u, friction = Vec3::Zero();
  for (int j = 0; j < num.motor_substeps; ++j) {
    const Vec3 theta_rate_mid = JointRates(s, gear) + 0.5 * h * s.theta_accel;
    loads = CalcWristLoads(m, R_sp, J_inv, theta_rate_mid, s.theta_accel);
    duct_torque_sum += loads.duct_torque;
    for (int k = 0; k < 3; ++k) {
      MotorState& ms = s.motor[static_cast<std::size_t>(k)];
      double uk = u[k];
      if (dp.current_limit > 0.0 && std::abs(ms.current) >= dp.current_limit) {
        // Current fold-back: hold di/dt = 0 instead of driving |i| further up.
        const double hold = dp.resistance * ms.current + dp.k_omega * ms.speed;
        if (Sgn(uk - hold) == Sgn(ms.current)) uk = hold;
      }
      u_applied[k] = uk;
      const double w_old = ms.speed;
      double fr = 0.0;
      double dtheta_m = 0.0;
      if (k == fault_k && dp.fault_kind == DriveFault::kStuck) {
        // Seized shaft: ω ≡ 0, only the armature current evolves (as in the stick phase).
        ms.speed = 0.0;
        ms.stuck = true;
        IntegrateStuckCurrent(m, uk, ms);
        fr = dp.k_m * ms.current - loads.shaft_torque[k];  // the seizure holds whatever is applied
      } else if (k == fault_k && dp.fault_kind == DriveFault::kSlowed) {
        // Weakened motor: the missing torque (1 − s) K_m i acts as an extra load over the sub-step.
        const double lost = (1.0 - dp.fault_torque_scale) * dp.k_m * ms.current;
        dtheta_m = StepDrive(m, uk, loads.shaft_torque[k] + lost, ms, &fr);
      } else {
        dtheta_m = StepDrive(m, uk, loads.shaft_torque[k], ms, &fr);
      }
      friction[k] = fr;
      if (dp.current_limit > 0.0) ms.current = std::clamp(ms.current, -dp.current_limit, dp.current_limit);
      s.theta[k] += dtheta_m / gear;
      s.theta_accel[k] = ms.stuck ? 0.0 : (ms.speed - w_old) / (gear * h);
    }
  }
  const double inv_sub = 1.0 / num.motor_substeps;

  // FK at the new joint angles, warm-started from the cache; skipped when no joint moved (all
  // drives stuck), because the cache is then exact.
  // The warm start is predicted to first order, R ≈ exp([J⁻¹ Δθ]×) R_start, which leaves Newton
  // a residual of O(|Δθ|²) instead of O(|Δθ|).
  // The O(|Δθ|²) part of that residual changes little from one step to the next, so the rotation
  // Newton had to add last step (fk_correction) is added to the guess as well: Newton then
  // starts from O(|Δθ|³) and mostly needs a single iteration.
  FkStatus fk_status = FkStatus::kOk;
  if (s.theta != theta_start) {
    const Vec3 rot = J_inv * (s.theta - theta_start) + s.fk_correction;
    const Quat dq(1.0, 0.5 * rot.x(), 0.5 * rot.y(), 0.5 * rot.z());
    UpdateJointTrig(s);
    const FkResult fk =
        SolveFkPose(m.wrist(), s.theta, s.cos_theta, s.sin_theta, Quat((dq * s.q_sp).normalized()));
    fk_status = fk.status;
    if (fk.status == FkStatus::kNotConverged) {
      if (status == StepStatus::kOk) status = StepStatus::kFkFailed;
      s.fk_correction.setZero();
    } else {
      CacheWrist(fk, s);
      // A recovered FK did not start from the guess: its steps say nothing about the next one.
      if (fk.status == FkStatus::kOk) s.fk_correction += fk.correction; else s.fk_correction.setZero();
    }
  } else {
    s.fk_correction.setZero();
  }

  // Mean wrist reaction over the step, in {s}: the water torque on the duct (mean of the
  // sub-steps) and the rate of change of the moving frame's angular momentum H = I_s J⁻¹ θ̇
  // between the poses at the step's start and end. The momentum balance carries the inertial and
  // gyroscopic terms and the change of J⁻¹ along the step, which a sum of I_s J⁻¹ θ̈ misses.
  const Vec3 rate_end = JointRates(s, gear);
  const bool end_pose = !s.wrist_singular && fk_status != FkStatus::kNotConverged;
  const Vec3 moment_mean_s =
      (FrameMomentum(m.duct(), end_pose ? s.J_inv : J_inv, end_pose ? Vec3(s.R_sp.col(2)) : t_s, rate_end) -
       FrameMomentum(m.duct(), J_inv, t_s, rate_start)) / dt -
      duct_torque_sum * inv_sub * t_s;

  // Hull wrench in {b}: thrust at P, propeller reaction, wrist (duct + platform) reaction.
  const Vec3 F_thrust = prop.thrust * t_b;
  Vec6 tau;
  tau.head<3>() = F_thrust;
  tau.tail<3>() = MomentAboutG(F_thrust, hp.thrust_arm) - pp.spin_direction * prop.torque * t_b - BodyFromWrist(moment_mean_s);
  StepHull(m, tau, current_0, s);

  // Gauss–Markov current variation (exact discretisation of a first-order process).
  if (m.current_varies()) {
    const Vec3& sig = m.environment().current_sigma;
    for (int k = 0; k < 3; ++k) {
      const double g = Gaussian(s);
      s.current_variation[k] = m.current_decay() * s.current_variation[k] + m.current_gain() * sig[k] * g;
    }
  }
  s.t += dt;

  if (out) {
    out->thrust = prop.thrust;
    out->prop_torque = prop.torque;
    out->duct_torque = duct_torque_sum * inv_sub;
    out->duct_rate = t_s.dot(J_inv * rate_end);
    out->t_b = t_b;
    out->current_0 = current_0;
    out->motor_voltage = u_applied;
    out->motor_load = loads.shaft_torque;
    out->motor_friction = friction;
    for (std::size_t k = 0; k < 3; ++k) out->motor_stuck[k] = s.motor[k].stuck;
    out->joint_torque = loads.joint_torque;
    out->fk_status = fk_status;
    out->force_b = tau.head<3>();
    out->moment_b = tau.tail<3>();
  }

  // Exploding or non-finite state.
  const bool finite = s.p_0G.allFinite() && s.v_b.allFinite() && s.w_b.allFinite() &&
                      s.q_0b.coeffs().allFinite() && s.theta.allFinite() && std::isfinite(s.prop_speed) &&
                      std::isfinite(s.motor[0].current + s.motor[1].current + s.motor[2].current +
                                    s.motor[0].speed + s.motor[1].speed + s.motor[2].speed);
  if (!finite || s.v_b.norm() > 1e3 || s.w_b.norm() > 1e4 ||
      std::abs(s.motor[0].speed) + std::abs(s.motor[1].speed) + std::abs(s.motor[2].speed) > 1e7) {
    return StepStatus::kNonFinite;
  }
  return status;
}

Deflection ThrustDeflection(const PlantState& s) { return FkDeflection(s.R_sp); }

double DuctAngle(const PlantModel& m, const PlantState& s) { return FkDuctAngle(m.wrist(), s.theta, s.R_sp); }

SensorData Measure(const PlantModel& m, const PlantState& s, double t, EulerCarry* euler) {
  SensorData d;
  d.t = t;
  d.theta = s.theta;
  const double gear = m.drives().gear_ratio;
  for (std::size_t k = 0; k < 3; ++k) {
    d.theta_rate[static_cast<Eigen::Index>(k)] = s.motor[k].speed / gear;
    d.motor_current[static_cast<Eigen::Index>(k)] = s.motor[k].current;
  }
  d.prop_speed = s.prop_speed;
  d.p_0G = s.p_0G;
  d.v_b = s.v_b;
  const Mat3 R = s.q_0b.toRotationMatrix();
  const EulerAngles e = euler ? EulerFromRotation(R, *euler) : EulerFromRotation(R);
  d.heading = e.heading;
  d.pitch = e.pitch;
  d.roll = e.roll;
  d.w_b = s.w_b;
  return d;
}

}  // namespace swan
