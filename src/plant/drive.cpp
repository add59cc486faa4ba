// The wrist drive model in one place: the explicit integrator kernels, the discretisation Build
// prepares, the sub-step with located stick–slip switches, and what one drive does in a sub-step
// of the plant (current fold-back, injected faults). math.md §5; docs/plant.md "Wrist drives and
// their coupling".
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "plant_internal.hpp"
#include "swan/plant/plant.hpp"

namespace swan {
namespace {

inline double Sgn(double x) { return (x > 0.0) - (x < 0.0); }

struct DriveIncrement {
  double current, speed, angle;  ///< i⁺ [A], ω⁺ [rad/s], Δθ_m [rad]
};

/// One explicit step of length tau of L i' = u − R i − K_ω ω, J ω' = K_m i − b ω − d with constant
/// (u, d): rk4, or semi-implicit Euler (current first, then speed with the new current). The exact
/// integrator does not come here: it uses the matrices of its zero-order-hold discretisation.
DriveIncrement ExplicitDriveStep(const DriveParams& p, MotorIntegrator integrator, double tau, double i, double w,
                                 double u, double d) {
  if (integrator == MotorIntegrator::kSemiImplicitEuler) {
    const double i1 = i + tau * (u - p.resistance * i - p.k_omega * w) / p.inductance;
    const double w1 = w + tau * (p.k_m * i1 - p.viscous_friction * w - d) / p.rotor_inertia;
    return {i1, w1, tau * w1};
  }
  struct Rate {
    double di, dw;
  };
  auto ode = [&](double ii, double ww) {
    return Rate{(u - p.resistance * ii - p.k_omega * ww) / p.inductance,
                (p.k_m * ii - p.viscous_friction * ww - d) / p.rotor_inertia};
  };
  const Rate k1 = ode(i, w);
  const Rate k2 = ode(i + 0.5 * tau * k1.di, w + 0.5 * tau * k1.dw);
  const Rate k3 = ode(i + 0.5 * tau * k2.di, w + 0.5 * tau * k2.dw);
  const Rate k4 = ode(i + tau * k3.di, w + tau * k3.dw);
  const double w2 = w + 0.5 * tau * k1.dw, w3 = w + 0.5 * tau * k2.dw, w4 = w + tau * k3.dw;
  return {i + (tau / 6.0) * (k1.di + 2.0 * k2.di + 2.0 * k3.di + k4.di),
          w + (tau / 6.0) * (k1.dw + 2.0 * k2.dw + 2.0 * k3.dw + k4.dw), (tau / 6.0) * (w + 2.0 * w2 + 2.0 * w3 + w4)};
}

/// The electrical part alone while the shaft is stuck (ω ≡ 0), one explicit step of length tau.
double ExplicitStuckCurrent(const DriveParams& p, MotorIntegrator integrator, double tau, double i, double u) {
  if (integrator == MotorIntegrator::kSemiImplicitEuler) {
    return i + tau * (u - p.resistance * i) / p.inductance;
  }
  const double a = -p.resistance / p.inductance, b = u / p.inductance;
  const double ha = tau * a;  // RK4 of the scalar linear ODE i' = a i + b
  const double g = 1.0 + ha + ha * ha / 2.0 + ha * ha * ha / 6.0 + ha * ha * ha * ha / 24.0;
  return g * i + (g - 1.0) / a * b;
}

/// exp(M) for a small matrix by scaling and squaring with a Taylor series (Build time only).
template <int N>
Eigen::Matrix<double, N, N> ExpMatrix(const Eigen::Matrix<double, N, N>& M) {
  using MatN = Eigen::Matrix<double, N, N>;
  const double norm = M.cwiseAbs().rowwise().sum().maxCoeff();
  int squarings = 0;
  double scale = 1.0;
  while (norm * scale > 0.25) {
    scale *= 0.5;
    ++squarings;
  }
  const MatN A = M * scale;
  MatN term = MatN::Identity(), sum = MatN::Identity();
  for (int k = 1; k <= 20; ++k) {
    term = term * A / static_cast<double>(k);
    sum += term;
  }
  for (int k = 0; k < squarings; ++k) sum = sum * sum;
  return sum;
}

/// The map of one piece of length tau with the explicit integrator: it is affine in (i, ω, u, d)
/// too, so its columns are the steps from the unit vectors.
DrivePiece ExplicitPiece(const DriveParams& p, MotorIntegrator integrator, double tau) {
  DrivePiece piece;
  const double unit[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
  for (int c = 0; c < 4; ++c) {
    const DriveIncrement x = ExplicitDriveStep(p, integrator, tau, unit[c][0], unit[c][1], unit[c][2], unit[c][3]);
    piece.map.col(c) << x.current, x.speed, x.angle;
  }
  piece.stuck_a = ExplicitStuckCurrent(p, integrator, tau, 1.0, 0.0);
  piece.stuck_b = ExplicitStuckCurrent(p, integrator, tau, 0.0, 1.0);
  return piece;
}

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
  const DriveIncrement x = ExplicitDriveStep(m.drives(), integrator, m.motor_step(), s.current, s.speed, u, d);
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
    s.current = ExplicitStuckCurrent(m.drives(), integrator, m.motor_step(), s.current, u);
  }
}

/// A drive sub-step in which the friction phase changes: the shaft comes to rest, reverses or
/// breaks away. The sub-step is split in units of h / 2^K (K = kDriveEventLevels); each phase is
/// marched with the pieces h, h/2, h/4, ... of the integrator's own map that fit in the time left,
/// taking a piece only when the phase still holds at its end (a bisection), so the switch is
/// located to one unit, where the next phase starts. Phases: stuck (ω ≡ 0 while
/// |K_m i − τ_load| ≤ M_s), or slipping in direction `dir` against M_c until ω changes sign.
/// Starts from the state at the sub-step start.
double StepDriveWithSwitches(const PlantModel& m, double u, double load, bool stuck, double dir, MotorState& s,
                             double* friction_out) {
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

DriveDiscretisation MakeDriveDiscretisation(const DriveParams& p, MotorIntegrator integrator, double h) {
  // Exact ZOH discretisation of (i, ω, θ_m) with inputs (u, d), math.md §5, and the maps over
  // h / 2^j that locate the stick–slip switches (piece[0] is the whole sub-step).
  DriveDiscretisation z;
  const double j_m = p.rotor_inertia, tau_e = p.inductance / p.resistance;
  Eigen::Matrix<double, 5, 5> aug = Eigen::Matrix<double, 5, 5>::Zero();
  aug(0, 0) = -p.resistance / p.inductance;
  aug(0, 1) = -p.k_omega / p.inductance;
  aug(1, 0) = p.k_m / j_m;
  aug(1, 1) = -p.viscous_friction / j_m;
  aug(2, 1) = 1.0;
  aug(0, 3) = 1.0 / p.inductance;
  aug(1, 4) = -1.0 / j_m;
  if (!aug.allFinite()) return z;
  const Eigen::Matrix<double, 5, 5> e = ExpMatrix<5>(aug * h);
  z.phi = e.topLeftCorner<3, 3>();
  z.gamma = e.topRightCorner<3, 2>();
  z.stuck_a = std::exp(-h / tau_e);
  z.stuck_b = (1.0 - z.stuck_a) / p.resistance;
  for (int j = 0; j <= kDriveEventLevels; ++j) {
    const double tau = std::ldexp(h, -j);
    DrivePiece& piece = z.piece[static_cast<std::size_t>(j)];
    if (integrator != MotorIntegrator::kExact) {
      piece = ExplicitPiece(p, integrator, tau);
      continue;
    }
    const Eigen::Matrix<double, 5, 5> ej = j == 0 ? e : ExpMatrix<5>(aug * tau);
    piece.map << ej.block<3, 2>(0, 0), ej.block<3, 2>(0, 3);
    piece.stuck_a = std::exp(-tau / tau_e);
    piece.stuck_b = (1.0 - piece.stuck_a) / p.resistance;
  }
  return z;
}

void CheckDriveStep(const DriveParams& p, const PlantNumerics& numerics, std::vector<Violation>& out) {
  const double h = numerics.dt / std::max(1, numerics.motor_substeps);
  const double tau_e = p.inductance / p.resistance;
  const std::string key = "simulation.motor_substeps", value = std::to_string(numerics.motor_substeps);
  const std::string step = "motor sub-step dt/motor_substeps = " + FormatNumber(h) + " s must be <= ";
  if (numerics.motor_integrator == MotorIntegrator::kExact) {
    // Exact for the linear part; friction and load are held over h, so keep h below L/(2R).
    if (h > 0.5 * tau_e) {
      out.push_back(
          {key, value, step + "L/(2R) = " + FormatNumber(0.5 * tau_e) + " s with the exact motor integrator"});
    }
  } else if (h > tau_e / 20.0) {
    out.push_back(
        {key, value, step + "L/(20 R) = " + FormatNumber(tau_e / 20.0) + " s with an explicit motor integrator"});
  }
}

double StepDrive(const PlantModel& m, double u, double load_shaft, MotorState& s, double* friction_out) {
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

namespace plant_internal {

int ActiveDriveFault(const DriveParams& p, double t) {
  return (p.fault_motor > 0 && t >= p.fault_time) ? p.fault_motor - 1 : -1;
}

Vec3 DriveVoltages(const DriveParams& p, const ActuatorCommand& cmd, int fault) {
  Vec3 u;
  for (int k = 0; k < 3; ++k) {
    u[k] = std::clamp(cmd.motor_voltage[k], -p.voltage_limit, p.voltage_limit);
    if (k == fault && p.fault_kind == DriveFault::kRunaway) u[k] = p.voltage_limit;  // the amplifier ran away
    if (!cmd.drive_enabled[static_cast<std::size_t>(k)]) u[k] = 0.0;                 // power cut: winding shorted
  }
  return u;
}

DriveSubStep StepPlantDrive(const PlantModel& m, double u, double load_shaft, bool faulty, MotorState& ms) {
  const DriveParams& p = m.drives();
  DriveSubStep r;
  if (p.current_limit > 0.0 && std::abs(ms.current) >= p.current_limit) {
    // Current fold-back: hold di/dt = 0 instead of driving |i| further up.
    const double hold = p.resistance * ms.current + p.k_omega * ms.speed;
    if (Sgn(u - hold) == Sgn(ms.current)) u = hold;
  }
  r.voltage = u;
  if (faulty && p.fault_kind == DriveFault::kStuck) {
    // Seized shaft: ω ≡ 0, only the armature current evolves (as in the stick phase).
    ms.speed = 0.0;
    ms.stuck = true;
    IntegrateStuckCurrent(m, u, ms);
    r.friction = p.k_m * ms.current - load_shaft;  // the seizure holds whatever is applied
  } else if (faulty && p.fault_kind == DriveFault::kSlowed) {
    // Weakened motor: the missing torque (1 − s) K_m i acts as an extra load over the sub-step.
    const double lost = (1.0 - p.fault_torque_scale) * p.k_m * ms.current;
    r.shaft_angle = StepDrive(m, u, load_shaft + lost, ms, &r.friction);
  } else {
    r.shaft_angle = StepDrive(m, u, load_shaft, ms, &r.friction);
  }
  if (p.current_limit > 0.0) ms.current = std::clamp(ms.current, -p.current_limit, p.current_limit);
  return r;
}

}  // namespace plant_internal
}  // namespace swan
