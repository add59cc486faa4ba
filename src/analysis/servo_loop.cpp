// The drive servo loop broken at the amplifier voltage: the motor two ways (transfer function,
// central differences of StepDrive), StepServo's PID as a sampled system, the loop and the reports
// of a scenario (math.md §12.2, §12.3; analysis.md §3).
#include "swan/analysis/servo_loop.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "swan/plant/drive.hpp"
#include "swan/plant/plant.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/wrist/wrist.hpp"

namespace swan {
namespace {

/// (i, ω_m, θ_m) after `steps` drive sub-steps from (i, ω_m, 0) with the voltage u held, no load.
Eigen::Vector3d DriveOverPeriod(const PlantModel& m, int steps, double i, double w, double u) {
  MotorState s;
  s.current = i;
  s.speed = w;
  s.stuck = false;
  double theta = 0.0;
  for (int k = 0; k < steps; ++k) theta += StepDrive(m, u, 0.0, s);
  return {s.current, s.speed, theta};
}

}  // namespace

StateSpace MotorTransferFunction(const DriveParams& p, double load_inertia) {
  // (L s + R)(J s + b) + K_m K_ω = L J s² + (L b + R J) s + (R b + K_m K_ω), times i_g s.
  const double j = p.rotor_inertia + load_inertia, g = p.gear_ratio;
  const std::vector<double> den{g * p.inductance * j, g * (p.inductance * p.viscous_friction + p.resistance * j),
                                g * (p.resistance * p.viscous_friction + p.k_m * p.k_omega), 0.0};
  StateSpace s = MakeTransferFunction({p.k_m}, den);
  s.state_names = {"x1", "x2", "x3"};
  s.input_names = {"u"};
  s.output_names = {"theta"};
  return s;
}

Eigen::Vector3d ReflectedLoadInertia(const PlantModel& m) {
  const FkResult fk = SolveFk(m.wrist(), m.wrist().theta_home());
  const Eigen::Matrix3d j_inv = fk.jacobian.inverse();  // ω_s = J⁻¹ θ̇ (CalcWristLoads)
  const Eigen::Vector3d t = fk.R_sp.col(2);
  const DuctParams& d = m.duct();
  const Eigen::Matrix3d i_s =
      d.inertia_transverse * Eigen::Matrix3d::Identity() + (d.inertia_axial - d.inertia_transverse) * t * t.transpose();
  const Eigen::Matrix3d joint = j_inv.transpose() * i_s * j_inv;
  const double g = m.drives().gear_ratio;
  return joint.diagonal() / (g * g * m.drives().gear_efficiency);
}

StateSpace LineariseDriveStep(const PlantModel& m, int steps_per_period, double period,
                              const DriveLinearisationOptions& o) {
  // The steady slipping point: K_m i0 = b ω0 + M_c (dry friction against the motion), u0 = R i0 + K_ω ω0.
  const DriveParams& p = m.drives();
  const double w0 = o.shaft_speed;
  const double i0 = (p.viscous_friction * w0 + p.coulomb_friction) / p.k_m;
  const double u0 = p.resistance * i0 + p.k_omega * w0;
  const std::array<double, 3> x0{i0, w0, u0};  // the perturbed variables: i, ω_m, u
  Eigen::Matrix<double, 3, 3> jac;             // columns: d(i⁺, ω⁺, Δθ_m) / d(i, ω_m, u)
  for (int c = 0; c < 3; ++c) {
    const double h = o.relative_step * std::max(1.0, std::abs(x0[static_cast<std::size_t>(c)]));
    std::array<double, 3> plus = x0, minus = x0;
    plus[static_cast<std::size_t>(c)] += h;
    minus[static_cast<std::size_t>(c)] -= h;
    jac.col(c) = (DriveOverPeriod(m, steps_per_period, plus[0], plus[1], plus[2]) -
                  DriveOverPeriod(m, steps_per_period, minus[0], minus[1], minus[2])) /
                 (2.0 * h);
  }
  StateSpace s;
  s.dt = period;
  s.A = Eigen::MatrixXd::Zero(3, 3);
  s.A.leftCols(2) = jac.leftCols(2);
  s.A(2, 2) = 1.0;  // θ_m⁺ = θ_m + Δθ_m: the angle does not act on the drive
  s.B = jac.col(2);
  s.C = Eigen::MatrixXd::Zero(1, 3);
  s.C(0, 2) = 1.0 / p.gear_ratio;
  s.D = Eigen::MatrixXd::Zero(1, 1);
  s.state_names = {"i", "omega_m", "theta_m"};
  s.input_names = {"u"};
  s.output_names = {"theta"};
  return s;
}

StateSpace ServoPid(const ServoParams& p, double period) {
  // StepServo with a = 1 − e^{−T/t_f}: ė_f⁺ = (1 − a) ė_f + a (e − e_prev)/T, e_prev⁺ = e,
  // u = k_y (e + t_d ė_f⁺) + I, I⁺ = I + k_y T/t_i e (math.md §12.3).
  const double a = 1.0 - std::exp(-period / p.t_f), t = period, k = p.k_y;
  const bool integral = p.t_i > 0.0;
  const int n = integral ? 3 : 2;
  StateSpace s;
  s.dt = period;
  s.A = Eigen::MatrixXd::Zero(n, n);
  s.B = Eigen::MatrixXd::Zero(n, 1);
  s.C = Eigen::MatrixXd::Zero(1, n);
  s.A(1, 0) = -a / t;
  s.A(1, 1) = 1.0 - a;
  s.B(0, 0) = 1.0;
  s.B(1, 0) = a / t;
  s.C(0, 0) = -k * p.t_d * a / t;
  s.C(0, 1) = k * p.t_d * (1.0 - a);
  s.D = Eigen::MatrixXd::Constant(1, 1, k * (1.0 + p.t_d * a / t));
  s.state_names = {"e_prev", "e_rate"};
  if (integral) {
    s.A(2, 2) = 1.0;
    s.B(2, 0) = k * t / p.t_i;
    s.C(0, 2) = 1.0;
    s.state_names.push_back("integral");
  }
  s.input_names = {"e"};
  s.output_names = {"u"};
  return s;
}

StateSpace ServoLoop(const StateSpace& sampled_motor, const ServoParams& p, int delay_samples) {
  const StateSpace delayed = Series(MakeDelay(delay_samples, sampled_motor.dt), sampled_motor);
  return Series(delayed, ServoPid(p, sampled_motor.dt));
}

StateSpace ServoClosedLoop(const StateSpace& motor, const ServoParams& p, const ControllerModelParams& m,
                           const AllocationParams& allocation) {
  // State z = (x_m, x_c, v, r_prev): drive, PID, filtered reference rate, previous reference.
  // A tick with reference r: e = r − C_m x_m, v⁺ = (1 − g) v + g (r − r_prev)/T,
  // u = C_c x_c + D_c e + k_ff v⁺, x_m⁺ = A_m x_m + B_m u, x_c⁺ = A_c x_c + B_c e, r_prev⁺ = r.
  const double t = motor.dt;
  const StateSpace pid = ServoPid(p, t);
  const double g = allocation.rate_filter_time > 0.0 ? 1.0 - std::exp(-t / allocation.rate_filter_time) : 1.0;
  const double k_ff =
      m.gear_ratio * ((p.back_emf_feedforward ? m.back_emf_constant : 0.0) +
                      (p.friction_compensation ? m.motor_resistance * m.viscous_friction / m.torque_constant : 0.0));
  const Eigen::Index nm = motor.A.rows(), nc = pid.A.rows(), iv = nm + nc, ir = iv + 1, n = ir + 1;
  // u = u_x z + u_r r
  Eigen::RowVectorXd u_x = Eigen::RowVectorXd::Zero(n);
  u_x.head(nm) = -pid.D(0, 0) * motor.C.row(0);
  u_x.segment(nm, nc) = pid.C.row(0);
  u_x[iv] = k_ff * (1.0 - g);
  u_x[ir] = -k_ff * g / t;
  const double u_r = pid.D(0, 0) + k_ff * g / t;
  StateSpace s;
  s.dt = t;
  s.A = Eigen::MatrixXd::Zero(n, n);
  s.B = Eigen::MatrixXd::Zero(n, 1);
  s.A.topLeftCorner(nm, nm) = motor.A;
  s.A.topRows(nm) += motor.B.col(0) * u_x;
  s.B.col(0).head(nm) = motor.B.col(0) * u_r;
  s.A.block(nm, 0, nc, nm) = -pid.B.col(0) * motor.C.row(0);
  s.A.block(nm, nm, nc, nc) = pid.A;
  s.B.col(0).segment(nm, nc) = pid.B.col(0);
  s.A(iv, iv) = 1.0 - g;
  s.A(iv, ir) = -g / t;
  s.B(iv, 0) = g / t;
  s.B(ir, 0) = 1.0;
  s.C = Eigen::MatrixXd::Zero(1, n);
  s.C.leftCols(nm) = motor.C.row(0);
  s.D = Eigen::MatrixXd::Zero(1, 1);
  s.state_names = motor.state_names;
  s.state_names.insert(s.state_names.end(), pid.state_names.begin(), pid.state_names.end());
  s.state_names.insert(s.state_names.end(), {"ref_rate", "ref_prev"});
  s.input_names = {"theta_ref"};
  s.output_names = {"theta"};
  return s;
}

StateSpace ScenarioSampledMotor(const ScenarioModel& model) {
  const PlantNumerics& numerics = model.params.simulation.numerics;
  const double period = numerics.dt * static_cast<double>(model.servo_every);
  const int steps = static_cast<int>(model.servo_every) * std::max(1, numerics.motor_substeps);
  return LineariseDriveStep(model.plant, steps, period);
}

StateSpace ScenarioServoClosedLoop(const ScenarioModel& model) {
  const TvcParams& tvc = model.params.controller.tvc;
  return ServoClosedLoop(ScenarioSampledMotor(model), tvc.servo, tvc.model, tvc.allocation);
}

std::vector<LoopReport> ServoLoopReports(const ScenarioModel& model) {
  const ServoParams& servo = model.params.controller.tvc.servo;
  // The three drives share one parameter set (DriveParams), so their loops are the same; each is
  // reported under its own name so that a per-drive change shows.
  const StateSpace motor = ScenarioSampledMotor(model);
  const double period = motor.dt;
  std::vector<LoopReport> reports;
  for (int k = 1; k <= 3; ++k) {
    for (const int delay : {0, 1}) {
      LoopReport r;
      r.name = "drive" + std::to_string(k) + "_servo" + (delay == 0 ? "" : "_delay1");
      r.broken_at = "drive" + std::to_string(k) + " amplifier voltage u";
      r.construction = "StepDrive central differences, slipping at 20 rad/s";
      r.sample_time_s = period;
      r.delay_samples = delay;
      r.loop = ServoLoop(motor, servo, delay);
      r.margins = ComputeMargins(r.loop);
      reports.push_back(r);
    }
  }
  return reports;
}

}  // namespace swan
