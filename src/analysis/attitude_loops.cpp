// The attitude loops closed around the linearised vehicle (docs/linearization.md §5, §6).
#include "swan/analysis/attitude_loops.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

namespace swan {
namespace {

using Complex = std::complex<double>;

struct AxisNames {
  const char* rate;
  const char* angle;
  const char* input;
  double sign;  // δ* = sign · C(e), math.md §8
};

AxisNames NamesOf(AttitudeAxis axis) {
  if (axis == AttitudeAxis::kHeading) return {"q", "heading", "delta_r", 1.0};
  return {"r", "pitch", "delta_d", -1.0};
}

int IndexOf(const std::vector<std::string>& names, const char* name) {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::invalid_argument(std::string("linear model has no signal named ") + name);
  return static_cast<int>(it - names.begin());
}

// The PID as δ_cmd = g_e e + g_f x_f + g_I I (continuous form with the filter x_f' = (e − x_f)/T_f).
struct PidGains {
  double e, f, i;
};
PidGains ContinuousPid(const AttitudeBlockParams& g, double sign) {
  const double d = g.k_y * g.t1 / g.t_f;
  return {sign * (d + g.k_y * g.t2), -sign * d, sign * g.k_y};
}

// Plant plus servo lag as one continuous model with the deflection command as its only input.
struct Actuated {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  Eigen::RowVectorXd c;  // the angle
  Eigen::MatrixXd C;     // every plant output over the actuated state
};
Actuated WithServo(const LinearModel& plant, AttitudeAxis axis, double servo_lag) {
  const AxisNames n = NamesOf(axis);
  const int in = IndexOf(plant.input_names, n.input), out = IndexOf(plant.output_names, n.angle);
  const Eigen::Index np = plant.A.rows(), ns = servo_lag > 0.0 ? 1 : 0;
  Actuated a;
  a.A = Eigen::MatrixXd::Zero(np + ns, np + ns);
  a.b = Eigen::VectorXd::Zero(np + ns);
  a.A.topLeftCorner(np, np) = plant.A;
  if (ns) {
    a.A.block(0, np, np, 1) = plant.B.col(in);
    a.A(np, np) = -1.0 / servo_lag;
    a.b[np] = 1.0 / servo_lag;
  } else {
    a.b.head(np) = plant.B.col(in);
  }
  a.C = Eigen::MatrixXd::Zero(plant.C.rows(), np + ns);
  a.C.leftCols(np) = plant.C;
  a.c = a.C.row(out);
  return a;
}

// Plant plus servo sampled at the vehicle period: x⁺ = Φ x + Γ δ*, angle = c x, outputs C x.
struct SampledActuated {
  Eigen::MatrixXd Phi;
  Eigen::VectorXd Gam;
  Eigen::RowVectorXd c;
  Eigen::MatrixXd C;
  std::vector<std::string> servo_states;
};
SampledActuated ZohOfLag(const LinearModel& plant, AttitudeAxis axis, const LoopTiming& t) {
  const Actuated a = WithServo(plant, axis, t.servo_lag);
  const Eigen::Index na = a.A.rows();
  // ZOH: [Φ Γ; 0 1] = exp([A b; 0 0] dt).
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(na + 1, na + 1);
  aug.topLeftCorner(na, na) = a.A * t.sample_time;
  aug.col(na).head(na) = a.b * t.sample_time;
  const Eigen::MatrixXd E = aug.exp();
  SampledActuated s{E.topLeftCorner(na, na), E.col(na).head(na), a.c, a.C, {}};
  if (t.servo_lag > 0.0) s.servo_states.push_back("servo");
  return s;
}
// The servo closed loop z⁺ = A_s z + B_s δ*, δ = C_s z + D_s δ* at its period T_s; the vehicle
// behind a ZOH of δ at T_s; the pair lifted over the N = T/T_s servo ticks of one vehicle period.
SampledActuated LiftedServoLoop(const LinearModel& plant, AttitudeAxis axis, const LoopTiming& t) {
  const StateSpace& sv = t.servo_loop;
  const double ts = sv.dt;
  const long steps = ts > 0.0 ? std::lround(t.sample_time / ts) : 0;
  if (steps < 1 || std::abs(static_cast<double>(steps) * ts - t.sample_time) > 1e-9 * t.sample_time ||
      sv.inputs() != 1 || sv.outputs() != 1)
    throw std::invalid_argument("LoopTiming::servo_loop: a sampled SISO loop whose period divides sample_time");
  LoopTiming at_servo = t;
  at_servo.sample_time = ts;
  at_servo.servo_lag = 0.0;
  const SampledActuated v = ZohOfLag(plant, axis, at_servo);
  const Eigen::Index np = v.Phi.rows(), ns = sv.A.rows(), n = np + ns;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  M.topLeftCorner(np, np) = v.Phi;
  M.topRightCorner(np, ns) = v.Gam * sv.C.row(0);
  M.bottomRightCorner(ns, ns) = sv.A;
  b.head(np) = v.Gam * sv.D(0, 0);
  b.tail(ns) = sv.B.col(0);
  SampledActuated s{Eigen::MatrixXd::Identity(n, n),
                    Eigen::VectorXd::Zero(n),
                    Eigen::RowVectorXd::Zero(n),
                    Eigen::MatrixXd::Zero(v.C.rows(), n),
                    {}};
  for (long k = 0; k < steps; ++k) {
    s.Gam = M * s.Gam + b;
    s.Phi = M * s.Phi;
  }
  s.c.head(np) = v.c;
  s.C.leftCols(np) = v.C;
  for (const std::string& name : sv.state_names) s.servo_states.push_back("servo_" + name);
  return s;
}
SampledActuated Sampled(const LinearModel& plant, AttitudeAxis axis, const LoopTiming& t) {
  return t.servo_model == ServoModel::kLinearisedLoop ? LiftedServoLoop(plant, axis, t) : ZohOfLag(plant, axis, t);
}

std::vector<std::string> LoopOutputs(const LinearModel& plant) {
  std::vector<std::string> names = plant.output_names;
  names.push_back("delta_cmd");
  return names;
}

}  // namespace

LinearModel AxisChannel(const LinearModel& vehicle, AttitudeAxis axis) {
  const AxisNames n = NamesOf(axis);
  const int rate = IndexOf(vehicle.state_names, n.rate), angle = IndexOf(vehicle.state_names, n.angle);
  const int in = IndexOf(vehicle.input_names, n.input);
  LinearModel ch;
  ch.A.resize(2, 2);
  ch.A << vehicle.A(rate, rate), vehicle.A(rate, angle), vehicle.A(angle, rate), vehicle.A(angle, angle);
  ch.B.resize(2, 1);
  ch.B << vehicle.B(rate, in), vehicle.B(angle, in);
  ch.C = Eigen::MatrixXd::Identity(2, 2);
  ch.D = Eigen::MatrixXd::Zero(2, 1);
  ch.state_names = {n.rate, n.angle};
  ch.input_names = {n.input};
  ch.output_names = ch.state_names;
  return ch;
}

std::vector<double> ContinuousCharacteristic(const LinearModel& ch, AttitudeAxis axis, const AttitudeBlockParams& g) {
  const double sign = NamesOf(axis).sign;
  const double a = ch.A(0, 0), k = ch.A(0, 1), c = ch.A(1, 0), b = ch.B(0, 0);
  // s (s² − a s − k c) + σ b c K_y (T1 s² + T2 s + 1) = 0
  const double bc = sign * b * c * g.k_y;
  return {1.0, -a + bc * g.t1, -k * c + bc * g.t2, bc};
}

std::vector<Complex> PolynomialRoots(const std::vector<double>& p) {
  const int n = static_cast<int>(p.size()) - 1;
  if (n < 1) return {};
  Eigen::MatrixXd comp = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) comp(0, j) = -p[static_cast<std::size_t>(j + 1)] / p[0];
  for (int i = 1; i < n; ++i) comp(i, i - 1) = 1.0;
  const Eigen::VectorXcd ev = comp.eigenvalues();
  return {ev.data(), ev.data() + ev.size()};
}

LinearModel ContinuousAttitudeLoop(const LinearModel& plant, AttitudeAxis axis, const AttitudeBlockParams& g,
                                   double servo_lag) {
  const Actuated a = WithServo(plant, axis, servo_lag);
  const PidGains k = ContinuousPid(g, NamesOf(axis).sign);
  const Eigen::Index na = a.A.rows(), iI = na, iF = na + 1, n = na + 2;
  LinearModel cl;
  cl.A = Eigen::MatrixXd::Zero(n, n);
  cl.B = Eigen::MatrixXd::Zero(n, 1);
  // δ_cmd = k.e (r − c x) + k.f x_f + k.i I
  cl.A.topLeftCorner(na, na) = a.A - k.e * a.b * a.c;
  cl.A.col(iF).head(na) = k.f * a.b;
  cl.A.col(iI).head(na) = k.i * a.b;
  cl.B.col(0).head(na) = k.e * a.b;
  cl.A.row(iI).head(na) = -a.c;  // I' = e
  cl.B(iI, 0) = 1.0;
  cl.A.row(iF).head(na) = -a.c / g.t_f;  // x_f' = (e − x_f)/T_f
  cl.A(iF, iF) = -1.0 / g.t_f;
  cl.B(iF, 0) = 1.0 / g.t_f;
  cl.C = Eigen::MatrixXd::Zero(a.C.rows() + 1, n);
  cl.C.topLeftCorner(a.C.rows(), na) = a.C;
  cl.C.row(a.C.rows()).head(na) = -k.e * a.c;
  cl.C(a.C.rows(), iF) = k.f;
  cl.C(a.C.rows(), iI) = k.i;
  cl.D = Eigen::MatrixXd::Zero(a.C.rows() + 1, 1);
  cl.D(a.C.rows(), 0) = k.e;
  cl.state_names = plant.state_names;
  if (servo_lag > 0.0) cl.state_names.push_back("servo");
  cl.state_names.insert(cl.state_names.end(), {"integral", "filter"});
  cl.input_names = {std::string(NamesOf(axis).angle) + "_ref"};
  cl.output_names = LoopOutputs(plant);
  return cl;
}

LinearModel DiscreteAttitudeLoop(const LinearModel& plant, AttitudeAxis axis, const AttitudeBlockParams& g,
                                 const LoopTiming& t) {
  const SampledActuated a = Sampled(plant, axis, t);
  const double dt = t.sample_time, sign = NamesOf(axis).sign;
  const Eigen::Index na = a.Phi.rows();
  const Eigen::MatrixXd& Phi = a.Phi;
  const Eigen::VectorXd& Gam = a.Gam;
  // AttitudeBlock::Update: x_f+ = a x_f + (1 − a) e, D = a (e − x_f)/T_f, I+ = I + e dt,
  // u = σ K_y (T1 D + T2 e + I+) = g_e e + g_f x_f + g_I I.
  const double af = std::exp(-dt / g.t_f), d = g.k_y * g.t1 * af / g.t_f;
  const double ge = sign * (d + g.k_y * g.t2 + g.k_y * dt), gf = -sign * d, gi = sign * g.k_y;
  const Eigen::Index delay = t.one_sample_delay ? 1 : 0, iU = na, iI = na + delay, iF = iI + 1, n = iF + 1;
  LinearModel cl;
  cl.dt = dt;
  cl.A = Eigen::MatrixXd::Zero(n, n);
  cl.B = Eigen::MatrixXd::Zero(n, 1);
  // The command row u_k over the loop state, and its set-point gain.
  Eigen::RowVectorXd u_row = Eigen::RowVectorXd::Zero(n);
  u_row.head(na) = -ge * a.c;
  u_row[iF] = gf;
  u_row[iI] = gi;
  cl.A.topLeftCorner(na, na) = Phi;
  if (delay) {
    cl.A.col(iU).head(na) = Gam;
    cl.A.row(iU) = u_row;
    cl.B(iU, 0) = ge;
  } else {
    cl.A.topRows(na) += Gam * u_row;
    cl.B.col(0).head(na) = ge * Gam;
  }
  cl.A.row(iI).head(na) = -dt * a.c;
  cl.A(iI, iI) += 1.0;
  cl.B(iI, 0) = dt;
  cl.A.row(iF).head(na) = -(1.0 - af) * a.c;
  cl.A(iF, iF) = af;
  cl.B(iF, 0) = 1.0 - af;
  cl.C = Eigen::MatrixXd::Zero(a.C.rows() + 1, n);
  cl.C.topLeftCorner(a.C.rows(), na) = a.C;
  cl.C.row(a.C.rows()) = u_row;
  cl.D = Eigen::MatrixXd::Zero(a.C.rows() + 1, 1);
  cl.D(a.C.rows(), 0) = ge;
  cl.state_names = plant.state_names;
  cl.state_names.insert(cl.state_names.end(), a.servo_states.begin(), a.servo_states.end());
  if (delay) cl.state_names.push_back("delayed_cmd");
  cl.state_names.insert(cl.state_names.end(), {"integral", "filter"});
  cl.input_names = {std::string(NamesOf(axis).angle) + "_ref"};
  cl.output_names = LoopOutputs(plant);
  return cl;
}

std::vector<Complex> Poles(const LinearModel& model) {
  const Eigen::VectorXcd ev = model.A.eigenvalues();
  std::vector<Complex> out;
  for (Eigen::Index k = 0; k < ev.size(); ++k) out.push_back(model.dt > 0.0 ? std::log(ev[k]) / model.dt : ev[k]);
  return out;
}

std::vector<double> StepResponse(const LinearModel& loop, AttitudeAxis axis, double amplitude, int samples,
                                 bool derivative_kick) {
  const int row = IndexOf(loop.output_names, NamesOf(axis).angle);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(loop.A.rows());
  // As AttitudeBlock on its first call: the derivative filter starts at the initial error (no kick).
  const auto f = std::find(loop.state_names.begin(), loop.state_names.end(), "filter");
  if (!derivative_kick && f != loop.state_names.end()) x[f - loop.state_names.begin()] = amplitude;
  std::vector<double> y;
  for (int k = 0; k < samples; ++k) {
    y.push_back(loop.C.row(row).dot(x) + loop.D(row, 0) * amplitude);
    x = loop.A * x + loop.B.col(0) * amplitude;
  }
  return y;
}

StateSpace DiscreteReferenceModel(const AttitudeReferenceParams& p, double dt) {
  if (!p.enabled()) throw std::invalid_argument("DiscreteReferenceModel: the reference model is off (omega_n = 0)");
  const double w2 = p.omega_n * p.omega_n;
  StateSpace d = DiscretiseZoh(MakeTransferFunction({w2}, {1.0, 2.0 * p.zeta * p.omega_n, w2}), dt);
  const Eigen::MatrixXd c = d.C;
  d.C = c * d.A;
  d.D = c * d.B;
  d.state_names = {"reference_1", "reference_2"};
  d.input_names = {"set_point"};
  d.output_names = {"shaped_set_point"};
  return d;
}

std::vector<double> ShapedStepResponse(const LinearModel& loop, AttitudeAxis axis, const AttitudeReferenceParams& p,
                                       double amplitude, int samples) {
  return StepResponse(Series(DiscreteReferenceModel(p, loop.dt), loop), axis, amplitude, samples);
}

std::function<Complex(double)> OpenLoopResponse(const LinearModel& plant, AttitudeAxis axis,
                                                const AttitudeBlockParams& g, const LoopTiming& t) {
  const AxisNames n = NamesOf(axis);
  const int in = IndexOf(plant.input_names, n.input), out = IndexOf(plant.output_names, n.angle);
  const Eigen::MatrixXcd A = plant.A.cast<Complex>();
  const Eigen::VectorXcd b = plant.B.col(in).cast<Complex>();
  const Eigen::RowVectorXcd c = plant.C.row(out).cast<Complex>();
  return [A, b, c, g, t, sign = n.sign](double w) {
    const Complex s(0.0, w);
    const Eigen::MatrixXcd sI_A = s * Eigen::MatrixXcd::Identity(A.rows(), A.cols()) - A;
    const Complex G = c * sI_A.partialPivLu().solve(b);
    const Complex pid = g.k_y * (g.t1 * s / (1.0 + g.t_f * s) + g.t2 + 1.0 / s);
    const Complex servo = t.servo_lag > 0.0 ? 1.0 / (1.0 + t.servo_lag * s) : Complex(1.0);
    return sign * pid * servo * std::exp(-s * t.delay) * G;
  };
}

StateSpace AttitudeOpenLoop(const LinearModel& plant, AttitudeAxis axis, const AttitudeBlockParams& g,
                            const LoopTiming& t) {
  const Actuated a = WithServo(plant, axis, t.servo_lag);
  const double dt = t.sample_time, sign = NamesOf(axis).sign;
  StateSpace channel;
  channel.A = a.A;
  channel.B = a.b;
  channel.C = a.c;
  channel.D = Eigen::MatrixXd::Zero(1, 1);
  // The same gains as DiscreteAttitudeLoop: u = g_e e + g_f x_f + g_I I, x_f⁺ = a x_f + (1 − a) e, I⁺ = I + e dt.
  const double af = std::exp(-dt / g.t_f), d = g.k_y * g.t1 * af / g.t_f;
  StateSpace pid;
  pid.dt = dt;
  pid.A = Eigen::Matrix2d{{af, 0.0}, {0.0, 1.0}};
  pid.B = Eigen::Vector2d{1.0 - af, dt};
  pid.C = Eigen::RowVector2d{-sign * d, sign * g.k_y};
  pid.D = Eigen::MatrixXd::Constant(1, 1, sign * (d + g.k_y * g.t2 + g.k_y * dt));
  StateSpace loop = t.one_sample_delay ? Series(pid, MakeDelay(1, dt)) : pid;
  if (t.servo_model == ServoModel::kFirstOrderLag) return Series(loop, DiscretiseZoh(channel, dt));
  const SampledActuated s = LiftedServoLoop(plant, axis, t);
  StateSpace lifted;
  lifted.dt = dt;
  lifted.A = s.Phi;
  lifted.B = s.Gam;
  lifted.C = s.c;
  lifted.D = Eigen::MatrixXd::Zero(1, 1);
  return Series(loop, lifted);
}

}  // namespace swan
