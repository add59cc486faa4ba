// The speed loop and the roll/duct loop broken at their actuator commands (docs/analysis.md §8.1,
// math.md §12.7).
#include "swan/analysis/speed_roll_loops.hpp"

#include <algorithm>
#include <cmath>

#include "swan/analysis/trim.hpp"
#include "swan/common/format.hpp"
#include "swan/plant/plant.hpp"
#include "swan/sim/scenario.hpp"

namespace swan {
namespace {

// The loop of a continuous plant and a controller of the same sample time: the plant behind a
// ZOH when sampled, the optional delay on the command, then the controller.
StateSpace CloseAround(const StateSpace& plant, const StateSpace& controller, double dt, bool one_sample_delay) {
  if (!(dt > 0.0)) return Series(plant, controller);
  const StateSpace held = DiscretiseZoh(plant, dt);
  const StateSpace forward = one_sample_delay ? Series(MakeDelay(1, dt), held) : held;
  return Series(forward, controller);
}

// The level trim's tilt of the thrust axis, ε = |(δd, δr)| for the small deflections of a trim.
double TrimTilt(const TrimResult& trim) { return std::hypot(trim.u[kUDeltaD], trim.u[kUDeltaR]); }

LoopReport SpeedReport(const ScenarioModel& model, const LinearModel& vehicle, const TrimResult& trim, double speed,
                       double period, bool delay) {
  const ControlParams& c = model.params.controller;
  LoopReport r;
  r.name = Printf("speed_U%s%s", FormatShortest(speed).c_str(), delay ? "_delay1" : "");
  r.broken_at = "speed controller output, thrust command T* (before n* = sqrt(T*/(rho D^4 K_T)))";
  r.construction = Printf(
      "level trim at %.6g m/s (thrust %.4g N, n %.4g rev/s), dn*/dT* %.4g rev/s/N, vehicle linearised by central "
      "differences (propeller lag, surge and its couplings) from n* to u, ZOH at the vehicle rate",
      speed, trim.thrust, trim.prop_speed, PropSpeedSlope(c.vehicle_model, trim.thrust));
  r.sample_time_s = period;
  r.delay_samples = delay ? 1 : 0;
  r.loop = SpeedOpenLoop(vehicle, c.speed, c.vehicle_model, trim.thrust, period, delay);
  r.margins = ComputeMargins(r.loop);
  return r;
}

LoopReport RollReport(const LinearModel& vehicle, const DuctPath& duct, const TorqueBalanceParams& gains, double speed,
                      double period, bool delay) {
  LoopReport r;
  r.name = Printf("roll_U%s%s", FormatShortest(speed).c_str(), delay ? "_delay1" : "");
  r.broken_at = "roll loop output, demanded roll moment M* (before sigma_dot*(M*) of the torque balance)";
  r.construction = Printf(
      "level trim at %.6g m/s, duct rate %.4g rad/s balancing the propeller torque, dsigma_dot*/dM* %.4g rad/s/(N m), "
      "duct drag slope 2 K_d |sigma_dot0| %.4g N m s/rad, duct inertia %.4g kg m^2, %.3g s drive lag on the joint "
      "reference sigma - roll, vehicle linearised by central differences from the roll torque to (roll, p), ZOH at "
      "the vehicle rate",
      speed, duct.duct_rate, duct.command_gain, duct.drag_slope, duct.inertia, duct.lag);
  r.sample_time_s = period;
  r.delay_samples = delay ? 1 : 0;
  r.loop = RollOpenLoop(vehicle, duct, gains, period, delay);
  r.margins = ComputeMargins(r.loop);
  return r;
}

}  // namespace

double PropSpeedSlope(const VehicleModelParams& m, double thrust) {
  // n = sqrt(T/c), c = ρD⁴K_T ⇒ dn/dT = 1/(2 sqrt(c T)).
  const double c = m.water_density * std::pow(m.prop_diameter, 4) * m.prop_kt;
  return 1.0 / (2.0 * std::sqrt(c * std::abs(thrust)));
}

StateSpace SpeedPlant(const LinearModel& vehicle, const VehicleModelParams& m, double thrust) {
  StateSpace s;
  s.A = vehicle.A;
  s.B = vehicle.B.col(kUProp) * PropSpeedSlope(m, thrust);
  s.C = vehicle.C.row(kXu);
  s.D = Eigen::MatrixXd::Zero(1, 1);
  s.state_names = vehicle.state_names;
  s.input_names = {"thrust_cmd"};
  s.output_names = {"u"};
  return s;
}

StateSpace SpeedPi(const SpeedParams& p, double dt) {
  // SpeedController::Update: I ← I + e dt first, then T* = ff + K_p e + K_i I (e = v* − u).
  StateSpace s;
  s.dt = dt;
  s.A = Eigen::MatrixXd::Constant(1, 1, 1.0);
  s.B = Eigen::MatrixXd::Constant(1, 1, dt);
  s.C = Eigen::MatrixXd::Constant(1, 1, p.ki);
  s.D = Eigen::MatrixXd::Constant(1, 1, p.kp + p.ki * dt);
  if (!(dt > 0.0)) {  // continuous: İ = u, y = K_p u + K_i I
    s.A(0, 0) = 0.0;
    s.B(0, 0) = 1.0;
    s.D(0, 0) = p.kp;
  }
  s.state_names = {"speed_integral"};
  s.input_names = {"u"};
  s.output_names = {"thrust_feedback"};
  return s;
}

StateSpace SpeedOpenLoop(const LinearModel& vehicle, const SpeedParams& gains, const VehicleModelParams& m,
                         double thrust, double dt, bool one_sample_delay) {
  return CloseAround(SpeedPlant(vehicle, m, thrust), SpeedPi(gains, dt), dt, one_sample_delay);
}

DuctPath RollDuctPath(const PlantModel& plant, const ControllerModelParams& model, double prop_speed, double tilt,
                      double lag) {
  // math.md §4.2: the plant's duct balances the screw at K_d σ̇0² = ρD⁵K_Q n²; the roll integral
  // drives the commanded rate there, so the controller's sqrt is linearised at the same |σ̇0|.
  DuctPath d;
  const double k_d = plant.duct().k_d;
  d.duct_rate = std::sqrt(plant.torque_gain() / k_d) * std::abs(prop_speed);
  d.drag_slope = 2.0 * k_d * d.duct_rate;
  d.inertia = plant.duct().inertia_axial;
  d.lag = lag;
  const double cos_tilt = std::max(std::cos(tilt), 0.1);  // as TorqueBalance::Update
  d.command_gain = -1.0 / (cos_tilt * 2.0 * model.duct_drag * d.duct_rate);
  return d;
}

StateSpace RollPlant(const LinearModel& vehicle, const DuctPath& d) {
  // ṡ = (g M* − a_ϑ x − s)/τ; torque along t_b: τ_t = −k s − I ṡ; ẋ = A x + b τ_t.
  const Eigen::Index n = vehicle.A.rows(), is = n;
  const Eigen::RowVectorXd roll_rate = vehicle.A.row(kXRoll);  // ϑ̇ = a_ϑ x (Euler kinematics)
  const Eigen::VectorXd b = vehicle.B.col(kURollTorque);
  const double inv_lag = 1.0 / d.lag, g = d.command_gain;
  StateSpace s;
  s.A = Eigen::MatrixXd::Zero(n + 1, n + 1);
  s.B = Eigen::MatrixXd::Zero(n + 1, 1);
  s.A.topLeftCorner(n, n) = vehicle.A + d.inertia * inv_lag * b * roll_rate;
  s.A.col(is).head(n) = (d.inertia * inv_lag - d.drag_slope) * b;
  s.B.col(0).head(n) = -d.inertia * inv_lag * g * b;
  s.A.row(is).head(n) = -inv_lag * roll_rate;
  s.A(is, is) = -inv_lag;
  s.B(is, 0) = inv_lag * g;
  s.C = Eigen::MatrixXd::Zero(2, n + 1);
  s.C.row(0).head(n) = vehicle.C.row(kXRoll);
  s.C.row(1).head(n) = vehicle.C.row(kXp);
  s.D = Eigen::MatrixXd::Zero(2, 1);
  s.state_names = vehicle.state_names;
  s.state_names.push_back("duct_rate_rel");
  s.input_names = {"roll_moment_cmd"};
  s.output_names = {"roll", "p"};
  return s;
}

StateSpace RollPid(const TorqueBalanceParams& p, double dt) {
  // TorqueBalance::Update: M* = −k_ϑ ϑ − k_p p − k_i I with the integral before this step's ϑ dt.
  StateSpace s;
  s.dt = dt;
  s.A = Eigen::MatrixXd::Constant(1, 1, dt > 0.0 ? 1.0 : 0.0);
  s.B = Eigen::RowVector2d{dt > 0.0 ? dt : 1.0, 0.0};
  s.C = Eigen::MatrixXd::Constant(1, 1, p.k_roll_int);
  s.D = Eigen::RowVector2d{p.k_roll, p.k_roll_rate};
  s.state_names = {"roll_integral"};
  s.input_names = {"roll", "p"};
  s.output_names = {"roll_moment_feedback"};
  return s;
}

StateSpace RollOpenLoop(const LinearModel& vehicle, const DuctPath& duct, const TorqueBalanceParams& gains, double dt,
                        bool one_sample_delay) {
  return CloseAround(RollPlant(vehicle, duct), RollPid(gains, dt), dt, one_sample_delay);
}

SpeedRollReports SpeedRollLoopReports(const ScenarioModel& model, const std::vector<double>& speeds) {
  SpeedRollReports out;
  const TvcParams& tvc = model.params.controller.tvc;
  const bool roll_feedback = tvc.duct.mode == TorqueBalanceMode::kFeedforwardAndRoll;
  const double period = model.params.simulation.numerics.dt * static_cast<double>(model.vehicle_every);
  for (const LevelPoint& point : LevelPoints(model.plant, speeds, out.refused)) {
    const double speed = point.speed;
    const TrimResult& trim = point.trim;
    const LinearModel& vehicle = point.vehicle;
    for (const bool delay : {false, true}) out.loops.push_back(SpeedReport(model, vehicle, trim, speed, period, delay));
    if (!roll_feedback) continue;
    const DuctPath duct = RollDuctPath(model.plant, tvc.model, trim.prop_speed, TrimTilt(trim), kDuctServoLag);
    if (duct.duct_rate >= tvc.duct.duct_rate_max) {
      out.refused.push_back(Printf("roll loop at %.6g m/s: the balancing duct rate %.4g rad/s is at duct_rate_max",
                                   speed, duct.duct_rate));
      continue;
    }
    for (const bool delay : {false, true})
      out.loops.push_back(RollReport(vehicle, duct, tvc.duct, speed, period, delay));
  }
  return out;
}

}  // namespace swan
