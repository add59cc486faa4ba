// The drive servo loop two ways (the motor's transfer function, discretised by ZOH, against central
// differences of the plant's StepDrive), StepServo against its state-space form, and margins.json.
#include "swan/analysis/servo_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "swan/control/servo.hpp"
#include "swan/plant/plant.hpp"
#include "swan/sim/scenario.hpp"

namespace swan {
namespace {

ScenarioModel DefaultScenario() {
  ScenarioParams p;
  p.name = "servo_loop_test";
  return ScenarioModel::Build(p);
}

double Period(const ScenarioModel& m) { return m.params.simulation.numerics.dt * static_cast<double>(m.servo_every); }
int Steps(const ScenarioModel& m) {
  return static_cast<int>(m.servo_every) * m.params.simulation.numerics.motor_substeps;
}

TEST(ServoLoop, TheHandWrittenMotorAndThePlantsDriveStepGiveTheSameLoop) {
  const ScenarioModel m = DefaultScenario();
  const double t = Period(m);
  const StateSpace hand = DiscretiseZoh(MotorTransferFunction(m.params.drives), t);
  const StateSpace plant = LineariseDriveStep(m.plant, Steps(m), t);
  for (const double w : {1.0, 30.0, 300.0, 1000.0, 3000.0}) {
    const std::complex<double> a = FrequencyResponse(hand, w), b = FrequencyResponse(plant, w);
    EXPECT_LT(std::abs(a - b), 1e-6 * std::abs(a)) << "at " << w << " rad/s";
  }
  const ServoParams& servo = m.params.controller.tvc.servo;
  for (const int delay : {0, 1}) {
    const LoopMargins ma = ComputeMargins(ServoLoop(hand, servo, delay));
    const LoopMargins mb = ComputeMargins(ServoLoop(plant, servo, delay));
    EXPECT_TRUE(ma.closed_loop_stable);
    EXPECT_TRUE(mb.closed_loop_stable);
    EXPECT_NEAR(ma.phase_margin_deg, mb.phase_margin_deg, 0.5) << "delay " << delay;
    EXPECT_NEAR(ma.gain_margin_db, mb.gain_margin_db, 0.1) << "delay " << delay;
    EXPECT_NEAR(ma.crossover_rad_s, mb.crossover_rad_s, 1e-3 * ma.crossover_rad_s);
    EXPECT_GT(ma.phase_margin_deg, 0.0);
    EXPECT_GT(ma.gain_margin_db, 0.0);
    std::printf("delay %d: hand PM %.4f deg GM %.4f dB wc %.3f rad/s DM %.4g s | plant PM %.4f deg GM %.4f dB\n", delay,
                ma.phase_margin_deg, ma.gain_margin_db, ma.crossover_rad_s, ma.delay_margin_s, mb.phase_margin_deg,
                mb.gain_margin_db);
  }
}

TEST(ServoLoop, TheCentralDifferencesDoNotDependOnTheirStep) {
  const ScenarioModel m = DefaultScenario();
  const ServoParams& servo = m.params.controller.tvc.servo;
  DriveLinearisationOptions o;
  std::vector<LoopMargins> margins;
  for (const double h : {1e-4, 5e-5, 2.5e-5}) {
    o.relative_step = h;
    margins.push_back(ComputeMargins(ServoLoop(LineariseDriveStep(m.plant, Steps(m), Period(m), o), servo, 0)));
  }
  for (std::size_t k = 1; k < margins.size(); ++k) {
    std::printf("h/%d: dPM %.3g deg, dGM %.3g dB\n", 1 << k, margins[k].phase_margin_deg - margins[0].phase_margin_deg,
                margins[k].gain_margin_db - margins[0].gain_margin_db);
    EXPECT_NEAR(margins[k].phase_margin_deg, margins[0].phase_margin_deg, 1e-4);
    EXPECT_NEAR(margins[k].gain_margin_db, margins[0].gain_margin_db, 1e-5);
  }
}

TEST(ServoLoop, TheReflectedFrameInertiaIsSmallAndChangesTheMarginsLittle) {
  // The frame's inertia seen at each shaft, 1/i_g² of a joint-side inertia of order 0.01 kg·m²:
  // about 1 % of the rotor's. Added to J it must lower the crossover and change the margins little.
  const ScenarioModel m = DefaultScenario();
  const Eigen::Vector3d load = ReflectedLoadInertia(m.plant);
  const ServoParams& servo = m.params.controller.tvc.servo;
  const LoopMargins bare =
      ComputeMargins(ServoLoop(DiscretiseZoh(MotorTransferFunction(m.params.drives), Period(m)), servo, 0));
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT(load[k], 0.0);
    EXPECT_LT(load[k], 0.05 * m.params.drives.rotor_inertia);
    const StateSpace motor = DiscretiseZoh(MotorTransferFunction(m.params.drives, load[k]), Period(m));
    const LoopMargins with = ComputeMargins(ServoLoop(motor, servo, 0));
    std::printf("drive %d: J_load %.4g kg m^2 (%.2f %% of J): PM %.4f deg GM %.4f dB wc %.3f rad/s\n", k + 1, load[k],
                100.0 * load[k] / m.params.drives.rotor_inertia, with.phase_margin_deg, with.gain_margin_db,
                with.crossover_rad_s);
    EXPECT_LT(with.crossover_rad_s, bare.crossover_rad_s);
    EXPECT_NEAR(with.phase_margin_deg, bare.phase_margin_deg, 1.0);
    EXPECT_NEAR(with.gain_margin_db, bare.gain_margin_db, 0.5);
  }
}

TEST(ServoLoop, ThePidStateSpaceIsStepServo) {
  // StepServo with θ = 0 and θ* = e_k, no feed-forward, far from saturation, integral on.
  ServoParams p;
  p.friction_compensation = false;
  p.back_emf_feedforward = false;
  p.t_i = 0.1;
  p.u_max = 1e9;
  const ControllerModelParams model;
  const double t = 1e-3;
  const StateSpace pid = ServoPid(p, t);
  ServoState state;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(pid.states());
  for (int k = 0; k < 200; ++k) {
    const double e = 1e-3 * std::sin(0.07 * k) + 2e-4 * std::cos(0.9 * k);
    if (k == 0) x(0) = e;  // the first call primes e_prev without a derivative kick
    const double u_servo = StepServo(p, model, e, 0.0, 0.0, t, state).voltage;
    const double u_ss = (pid.C * x)(0, 0) + pid.D(0, 0) * e;
    x = pid.A * x + pid.B * e;
    ASSERT_NEAR(u_servo, u_ss, 1e-9 * std::max(1.0, std::abs(u_servo))) << "tick " << k;
  }
}

TEST(ServoLoop, ProportionalOnlyIsUnstableAndFlagged) {
  // control-tvc.md §3: without the derivative the L/R pole eats the phase of the k_y = 400 loop.
  const ScenarioModel m = DefaultScenario();
  ServoParams p = m.params.controller.tvc.servo;
  p.t_d = 0.0;
  const StateSpace motor = DiscretiseZoh(MotorTransferFunction(m.params.drives), Period(m));
  const LoopMargins margins = ComputeMargins(ServoLoop(motor, p, 0));
  EXPECT_FALSE(margins.closed_loop_stable);
  EXPECT_LT(margins.phase_margin_deg, 0.0);
}

TEST(ServoLoop, ReportsOfAScenarioAndTheirJson) {
  const std::vector<LoopReport> reports = ServoLoopReports(DefaultScenario());
  ASSERT_EQ(reports.size(), 6u);
  const nlohmann::json j = nlohmann::json::parse(MarginsJsonText(reports));
  ASSERT_EQ(j["loops"].size(), 6u);
  const nlohmann::json& first = j["loops"][0];
  EXPECT_EQ(first["name"], "drive1_servo");
  EXPECT_EQ(first["delay_samples"], 0);
  EXPECT_EQ(j["loops"][1]["delay_samples"], 1);
  EXPECT_FALSE(first.contains("lower_gain_margin_db"));  // a stable loop: no lower gain margin
  EXPECT_EQ(first["absent"], nlohmann::json::array({"lower_gain_margin_db", "lower_gain_margin_rad_s"}));
  EXPECT_TRUE(first["closed_loop_stable"].get<bool>());
  EXPECT_NEAR(first["crossover_hz"].get<double>(), first["crossover_rad_s"].get<double>() / (2.0 * M_PI), 1e-9);
  // The computation delay costs phase: ω_c T of it at the crossover.
  EXPECT_LT(j["loops"][1]["phase_margin_deg"].get<double>(), first["phase_margin_deg"].get<double>());
}

}  // namespace
}  // namespace swan
