// The linear heading loop against the nonlinear closed-loop simulation (docs/linearization.md §6):
// the growing oscillation of the paper's gains, the linear vehicle and the linearised wrist servo
// against their simulated counterparts, and the closed-loop heading step.
#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include "analysis_test_util.hpp"
#include "swan/analysis/attitude_loops.hpp"
#include "swan/analysis/servo_loop.hpp"
#include "swan/analysis/trim.hpp"
#include "swan/common/angles.hpp"
#include "swan/control/reference_model.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"

namespace swan {
namespace {

struct Trace {
  std::vector<double> t, heading, heading_ref, delta_r, delta_r_ref;
};

class HeadingSink final : public TelemetrySink {
 public:
  explicit HeadingSink(Trace& out) : out_(out) {}
  void Write(const TelemetryRow& row) override {
    out_.t.push_back(row[static_cast<int>(Col::kT)]);
    out_.heading.push_back(row[static_cast<int>(Col::kHeading)]);
    out_.heading_ref.push_back(row[static_cast<int>(Col::kHeadingRef)]);
    out_.delta_r.push_back(row[static_cast<int>(Col::kDeltaR)]);
    out_.delta_r_ref.push_back(row[static_cast<int>(Col::kDeltaRRef)]);
  }

 private:
  Trace& out_;
};

// Level flight at 1 m/s along X0, the heading block's gains as given, the pitch block's defaults,
// no slip compensation (so the heading set-point is the bearing of the waypoint), ideal sensors.
// The first waypoint lies ahead (20 m); the second 2 km on, 1° to the left of X0, so that the
// set-point steps by step_deg when the first is reached. `start_deg` is the initial heading.
ScenarioModel HeadingScenario(const std::string& heading_gains, int duration, double start_deg, double step_deg,
                              const std::string& tvc = "", const std::string& top = "") {
  const double far = 2000.0, off = far * std::tan(DegToRad(step_deg));
  const std::string yaml =
      "name: heading_step\n"
      "initial: {position: [0, 0, 0], heading_deg: " +
      std::to_string(start_deg) +
      ", pitch_deg: 0, speed: 1}\n"
      "mission:\n"
      "  type: waypoints\n"
      "  waypoints: {points: [[20, 0, 0], [" +
      std::to_string(20.0 + far) + ", 0, " + std::to_string(-off) +
      "]], speed: 1, acceptance: 1}\n"
      "controller:\n"
      "  guidance: {slip_compensation: false}\n" +
      tvc +
      "  attitude:\n"
      "    heading: " +
      heading_gains +
      "\n"
      "simulation: {duration: " +
      std::to_string(duration) + ", record_rate: 100}\n" + top;
  return LoadAndBuildScenarioText(yaml, "heading_step", {});
}

Trace RunModel(const ScenarioModel& model) {
  Trace tr;
  HeadingSink sink(tr);
  const RunResult r = RunScenario(model, &sink);
  EXPECT_NE(r.status, RunStatus::kDiverged) << r.message;
  return tr;
}

Trace RunHeading(const std::string& heading_gains, int duration, double start_deg, double step_deg = 1.0) {
  return RunModel(HeadingScenario(heading_gains, duration, start_deg, step_deg));
}

TEST(AttitudeSim, PaperGainsOscillateNearThePredictedPeriod) {
  // Prediction: the unstable pair of the sampled linear loop (with servo lag and delay).
  const LinearModel lin = test::LevelLinearModel(test::DefaultPlant(), 1.0);
  const AttitudeParams paper = AttitudeParams::Paper();
  double growth = 0.0, omega = 0.0;
  for (std::complex<double> p : Poles(DiscreteAttitudeLoop(lin, AttitudeAxis::kHeading, paper.heading, {})))
    if (p.real() > growth) {
      growth = p.real();
      omega = std::abs(p.imag());
    }
  const double predicted = 2.0 * M_PI / omega;
  // Started 0.001° off the bearing, so that a few periods pass before the amplitude saturates.
  const Trace tr = RunHeading("{t1: 0.02, t2: 0.06, k_y: 10}", 60, 0.001);
  // Upward zero crossings of the heading (set-point ≈ 0): periods while |φ| < 2° (linear regime)
  // and over the last 20 s (limit cycle).
  std::vector<double> ups, ups_small;
  double amp_late = 0.0, amp = 0.0;
  for (std::size_t k = 1; k < tr.t.size(); ++k) {
    amp = std::max(amp, std::abs(tr.heading[k]));
    if (tr.heading[k - 1] < 0.0 && tr.heading[k] >= 0.0) {
      ups.push_back(tr.t[k]);
      if (amp < DegToRad(2.0)) ups_small.push_back(tr.t[k]);
    }
    if (tr.t[k] > 40.0) amp_late = std::max(amp_late, std::abs(tr.heading[k]));
  }
  ASSERT_GE(ups_small.size(), 2u);
  ASSERT_GE(ups.size(), 6u);
  const double linear = (ups_small.back() - ups_small.front()) / static_cast<double>(ups_small.size() - 1);
  const double late = (ups.back() - ups[ups.size() - 4]) / 3.0;
  std::printf(
      "paper gains: predicted period %.3f s (growth %.3f 1/s); measured %.3f s over %zu periods below 2 deg, "
      "limit cycle %.3f s, amplitude %.1f deg after 40 s\n",
      predicted, growth, linear, ups_small.size() - 1, late, RadToDeg(amp_late));
  EXPECT_GT(amp_late, DegToRad(10.0));  // it grows from 0.001°: unstable, as predicted
  EXPECT_NEAR(linear, predicted, 0.1 * predicted);
  EXPECT_GT(late, 1.3 * linear);  // saturation lengthens the limit cycle
}

// The linearised vehicle alone against the nonlinear plant: the deflection δr(t) the simulated
// wrist actually produced after a 0.25° heading set-point step (default gains) drives the linear
// model (ZOH over each 10 ms record interval of the interval's mean), and its heading is compared
// with the simulated one. This leaves out the controller and the servo (the servo: below).
TEST(AttitudeSim, LinearVehicleFollowsTheSimulatedHeadingForTheMeasuredDeflection) {
  const LinearModel lin = test::LevelLinearModel(test::DefaultPlant(), 1.0);
  const Trace tr = RunHeading("{}", 40, 0.0, 0.25);
  std::size_t k0 = 0;
  while (k0 + 1 < tr.t.size() && std::abs(tr.heading_ref[k0]) < DegToRad(0.125)) ++k0;
  ASSERT_GT(tr.t[k0], 15.0);
  const double dt = 0.01;
  const Eigen::Index n = lin.A.rows();
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + 1, n + 1);
  aug.topLeftCorner(n, n) = lin.A * dt;
  aug.col(n).head(n) = lin.B.col(kUDeltaR) * dt;
  const Eigen::MatrixXd E = aug.exp();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  // The deflection of the steady flight before the step (its mean over the last second) is the trim's.
  double dr0 = 0.0;
  for (std::size_t k = k0 - 100; k < k0; ++k) dr0 += tr.delta_r[k] / 100.0;
  const double h0 = tr.heading[k0];
  std::printf("delta_r before the step %.5f deg (at the step %.5f deg), heading drift over that second %.5f deg\n",
              RadToDeg(dr0), RadToDeg(tr.delta_r[k0]), RadToDeg(tr.heading[k0] - tr.heading[k0 - 100]));
  double worst = 0.0, peak = 0.0;
  for (std::size_t i = 0; i < 800 && k0 + i + 1 < tr.t.size(); ++i) {
    const double sim = tr.heading[k0 + i] - h0;
    worst = std::max(worst, std::abs(sim - x[kXHeading]));
    peak = std::max(peak, std::abs(sim));
    const double dr = 0.5 * (tr.delta_r[k0 + i] + tr.delta_r[k0 + i + 1]) - dr0;
    x = E.topLeftCorner(n, n) * x + E.col(n).head(n) * dr;
  }
  std::printf(
      "linear vehicle driven by the simulated delta_r: largest heading difference over 8 s %.5f deg, %.2f %% "
      "of the peak change %.4f deg\n",
      RadToDeg(worst), 100.0 * worst / peak, RadToDeg(peak));
  EXPECT_LT(worst, 0.02 * peak);
  // The controller side agrees too: the first deflection demand after the step is the sampled
  // block's g_e·Δe of DiscreteAttitudeLoop (its D output at x = 0): K_y (T1 a/T_f + T2 + dt) Δe.
  const AttitudeBlockParams g = AttitudeParams{}.heading;
  const double ge = g.k_y * (g.t1 * std::exp(-dt / g.t_f) / g.t_f + g.t2 + dt);
  const double step = tr.heading_ref[k0] - tr.heading_ref[k0 - 1];
  EXPECT_NEAR(tr.delta_r_ref[k0], ge * step, 0.01 * ge * step);
  // What the wrist made of that pulse: the area of δr over the first 0.3 s against the demand's.
  double area_ref = 0.0, area = 0.0;
  for (std::size_t i = 0; i < 30; ++i) {
    area_ref += tr.delta_r_ref[k0 + i] * dt;
    area += (tr.delta_r[k0 + i] - dr0) * dt;
  }
  std::printf("first demand %.4f deg (block %.4f deg); area of delta_r over 0.3 s %.5f deg s of the demand's %.5f\n",
              RadToDeg(tr.delta_r_ref[k0]), RadToDeg(ge * step), RadToDeg(area), RadToDeg(area_ref));
}

// The closed-loop heading step of the linear loop against the simulation (docs/linearization.md
// §6). The simulated change is the run with the set-point step minus the same run without it (the
// second waypoint straight ahead), so that whatever the steady flight does is taken out.
struct StepAgreement {
  double step{0.0};               ///< the simulated set-point step [rad]
  std::array<double, 3> worst{};  ///< largest |linear − simulated| over 2, 5, 8 s, over the step
};

constexpr std::array<std::size_t, 3> kWindows{200, 500, 800};  // 2, 5, 8 s at 100 Hz

StepAgreement CompareStep(double step_deg, ServoModel servo, bool delay, const std::string& tvc = "",
                          const std::string& top = "", const AttitudeReferenceParams& shape = {}) {
  // The reference model is written under controller.attitude, after the heading block's gains.
  const std::string gains = shape.enabled() ? "{}\n    reference: {omega_n: " + std::to_string(shape.omega_n) +
                                                  ", zeta: " + std::to_string(shape.zeta) + "}"
                                            : "{}";
  const ScenarioModel with = HeadingScenario(gains, 30, 0.0, step_deg, tvc, top);
  const Trace tr = RunModel(with), base = RunModel(HeadingScenario(gains, 30, 0.0, 0.0, tvc, top));
  std::size_t k0 = 0;
  while (k0 + 1 < tr.t.size() && std::abs(tr.heading_ref[k0] - base.heading_ref[k0]) < DegToRad(0.5 * step_deg)) ++k0;
  StepAgreement out;
  out.step = tr.heading_ref[k0] - base.heading_ref[k0];
  LoopTiming timing;
  timing.servo_model = servo;
  timing.one_sample_delay = delay;
  if (servo == ServoModel::kLinearisedLoop) timing.servo_loop = ScenarioServoClosedLoop(with);
  const LinearModel lin = test::LevelLinearModel(with.plant, 1.0);
  const LinearModel loop = DiscreteAttitudeLoop(lin, AttitudeAxis::kHeading, AttitudeParams{}.heading, timing);
  const std::vector<double> y = shape.enabled() ? ShapedStepResponse(loop, AttitudeAxis::kHeading, shape, out.step, 802)
                                                : StepResponse(loop, AttitudeAxis::kHeading, out.step, 802);
  // Row k0, the first with the new set-point, holds the state one vehicle period after the step
  // (the demand computed at the step acted over the period before the row): sample 1 of y.
  for (std::size_t i = 0; i < 800 && k0 + i < tr.t.size(); ++i) {
    const double d = std::abs(tr.heading[k0 + i] - base.heading[k0 + i] - y[i + 1]) / std::abs(out.step);
    for (int w = 0; w < 3; ++w)
      if (i < kWindows[static_cast<std::size_t>(w)])
        out.worst[static_cast<std::size_t>(w)] = std::max(out.worst[static_cast<std::size_t>(w)], d);
  }
  return out;
}

// The wrist alone: the simulated δr after a 0.0005° step (well inside every limit) against the
// linearised drive servo closed loop (ScenarioServoClosedLoop) fed the recorded demand δr*, held
// over each 10 ms vehicle period. A telemetry row holds the state at its time and the demand that
// acted over the period before it. Over the first 0.3 s (the D pulse and the servo's ringing).
TEST(AttitudeSim, LinearisedServoLoopFollowsTheSimulatedWrist) {
  const ScenarioModel with = HeadingScenario("{}", 30, 0.0, 0.0005);
  const Trace tr = RunModel(with), base = RunModel(HeadingScenario("{}", 30, 0.0, 0.0));
  std::size_t k0 = 0;
  while (k0 + 1 < tr.t.size() && std::abs(tr.heading_ref[k0] - base.heading_ref[k0]) < DegToRad(0.00025)) ++k0;
  const StateSpace sv = ScenarioServoClosedLoop(with);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(sv.A.rows());
  double worst = 0.0, peak = 0.0;
  for (std::size_t i = 0; i < 30; ++i) {
    const double ref = tr.delta_r_ref[k0 + i] - base.delta_r_ref[k0 + i];
    for (int j = 0; j < 10; ++j) z = sv.A * z + sv.B.col(0) * ref;
    const double sim = tr.delta_r[k0 + i] - base.delta_r[k0 + i];
    worst = std::max(worst, std::abs(sim - (sv.C * z)(0)));
    peak = std::max(peak, std::abs(sim));
  }
  std::printf(
      "wrist: linearised servo loop against the simulated delta_r, largest difference %.2f %% of the peak %.5f deg\n",
      100.0 * worst / peak, RadToDeg(peak));
  EXPECT_LT(worst, 0.02 * peak);
}

// The closed loop: DiscreteAttitudeLoop with the linearised servo loop (no extra delay: the
// simulation applies the demand over the period it was computed for) against the simulated
// heading, over 8 s. It agrees within 2 % of the step while nothing saturates: 0.002° with the
// default limits. A 0.05° step drives the servo into its 24 V limit (and the joint rate limit);
// with the two limits lifted (controller and plant at 1000 V, joint_rate_max 10000 rad/s) it is
// linear again. The first-order lag of 30 ms does not reach 2 %.
TEST(AttitudeSim, LinearLoopWithTheServoLoopMatchesTheSimulatedHeadingStep) {
  const StepAgreement a = CompareStep(0.002, ServoModel::kLinearisedLoop, false);
  const StepAgreement lag = CompareStep(0.002, ServoModel::kFirstOrderLag, false);
  const StepAgreement sat = CompareStep(0.05, ServoModel::kLinearisedLoop, false);
  const StepAgreement lifted =
      CompareStep(0.05, ServoModel::kLinearisedLoop, false,
                  "  servo: {u_max: 1000}\n  allocation: {joint_rate_max: 10000}\n", "drives: {voltage_limit: 1000}\n");
  for (const auto& [name, r] : {std::pair{"0.002 deg, servo loop", a}, std::pair{"0.002 deg, 30 ms lag", lag},
                                std::pair{"0.05 deg, servo loop", sat}, std::pair{"0.05 deg, limits lifted", lifted}})
    std::printf("heading step %s: largest difference over 2 s %.2f %%, 5 s %.2f %%, 8 s %.2f %% of the step\n", name,
                100 * r.worst[0], 100 * r.worst[1], 100 * r.worst[2]);
  EXPECT_LT(a.worst[2], 0.02);
  EXPECT_LT(lifted.worst[2], 0.02);
  EXPECT_GT(lag.worst[2], 0.02);  // the lag is the wrong model
  EXPECT_GT(sat.worst[2], 0.2);   // and 0.05° is outside the linear range at 24 V
}

// The 1° heading step of issue #20 with the set-point shaped by the reference model
// (controller.attitude.reference, docs/linearization.md §6.1). Unshaped, the step saturates the
// block, the drives' 24 V and the joint rate (above); shaped, the demands stay small and smooth and
// the sampled loop behind DiscreteReferenceModel follows the simulation. The map over ω_n and the
// step size is printed for the docs; the assertions: 1° within 2 % over 8 s at ω_n = 1, 4 and 6 rad/s,
// while the shaped set-point alone (the loop left out) and the unshaped step are far off.
TEST(AttitudeSim, ShapedOneDegreeStepMatchesTheLinearLoop) {
  for (double w : {1.0, 4.0, 6.0, 8.0, 12.0})
    for (double step : {1.0, 5.0}) {
      AttitudeReferenceParams p;
      p.omega_n = w;
      const StepAgreement a = CompareStep(step, ServoModel::kLinearisedLoop, false, "", "", p);
      const StepAgreement lag = CompareStep(step, ServoModel::kFirstOrderLag, false, "", "", p);
      std::printf(
          "shaped heading step %.0f deg, omega_n %.0f rad/s: servo loop %.2f / %.2f / %.2f %%, 30 ms lag %.2f %% "
          "(2 / 5 / 8 s)\n",
          step, w, 100 * a.worst[0], 100 * a.worst[1], 100 * a.worst[2], 100 * lag.worst[2]);
      if (step == 1.0 && w <= 6.0) EXPECT_LT(a.worst[2], 0.02) << "omega_n " << w;
    }
  const StepAgreement raw = CompareStep(1.0, ServoModel::kLinearisedLoop, false);
  std::printf("unshaped 1 deg step: %.2f %%\n", 100 * raw.worst[2]);
  EXPECT_GT(raw.worst[2], 0.2);
}

// The shaped set-point alone is not the heading: the comparison above checks the loop's dynamics,
// not only the filter's. And DiscreteReferenceModel (transfer function under a ZOH, lti.hpp) agrees
// with the controller's ReferenceModel (its own matrix exponential) sample by sample.
TEST(AttitudeSim, ReferenceModelAloneIsNotTheHeadingStep) {
  AttitudeReferenceParams p;
  p.omega_n = 4.0;
  const StateSpace f = DiscreteReferenceModel(p, 0.01);
  ReferenceModel m(p, true);
  m.Follow(0.0, 0.0);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(f.states());
  const double step = DegToRad(1.0);
  std::vector<double> shaped;
  for (int k = 0; k < 802; ++k) {
    const double y = (f.C * x)(0) + f.D(0, 0) * step;
    x = f.A * x + f.B.col(0) * step;
    EXPECT_NEAR(y, m.Step(step, 0.01), 1e-12);
    shaped.push_back(y);
  }
  const LinearModel lin = test::LevelLinearModel(test::DefaultPlant(), 1.0);
  LoopTiming timing;
  timing.one_sample_delay = false;
  const std::vector<double> y =
      ShapedStepResponse(DiscreteAttitudeLoop(lin, AttitudeAxis::kHeading, AttitudeParams{}.heading, timing),
                         AttitudeAxis::kHeading, p, step, 802);
  double worst = 0.0;
  for (std::size_t i = 0; i < 800; ++i) worst = std::max(worst, std::abs(y[i + 1] - shaped[i]) / step);
  std::printf("heading behind the loop against the shaped set-point alone: %.2f %% of the step\n", 100 * worst);
  EXPECT_GT(worst, 0.05);
}

}  // namespace
}  // namespace swan
