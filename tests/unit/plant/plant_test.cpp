// Whole-plant properties: determinism, step-size convergence, bad numbers, validation, sensors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "swan/common/error.hpp"
#include "swan/wrist/thrust.hpp"
#include "unit/plant/plant_test_util.hpp"

namespace swan {
namespace {

using test::PlantConfig;
using test::PlantRig;
using test::RunSteps;

/// A turning run: thrust axis held at δr = 10°, δd = −5° by the (stuck) drives, screw at 12 rev/s,
/// a varying current, and a small voltage pattern that keeps one drive moving.
struct TurningRun {
  PlantConfig c;
  double path_length{0.0};  ///< ∫|v| dt [m]
  TurningRun(double dt, int substeps) {
    c.numerics.dt = dt;
    c.numerics.motor_substeps = substeps;
    c.environment.current = Vec3(0.1, 0.0, -0.05);
  }
  PlantScratch last_w;  // the scratch Run ended with
  PlantState Run(double t_end, bool vary_current = false) {
    if (vary_current) c.environment.current_sigma = Vec3(0.05, 0.01, 0.05);
    const PlantModel m = c.Build();
    const IkResult ik = SolveThrustIk(m.wrist(), {DegToRad(-5.0), DegToRad(10.0)}, 0.0, 0.0);
    InitialConditions ic;
    ic.motor_q = ik.theta - m.wrist().theta_home();
    ic.speed = 0.5;
    PlantState s = MakeInitialState(m, ic);
    PlantScratch w = MakeScratch(m, s);
    ActuatorCommand cmd;
    cmd.prop_speed = 12.0;
    const int n = static_cast<int>(std::lround(t_end / c.numerics.dt));
    for (int k = 0; k < n; ++k) {
      cmd.motor_voltage = Vec3(0.0, 0.0, 0.25 * std::sin(0.7 * s.t));
      EXPECT_EQ(StepPlant(m, cmd, s, w, nullptr), StepStatus::kOk);
      path_length += s.v_b.norm() * c.numerics.dt;
    }
    last_w = w;
    return s;
  }
};

bool BitwiseEqual(const PlantState& a, const PlantState& b) {
  auto same = [](const auto& x, const auto& y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  bool eq = same(a.t, b.t) && same(a.p_0G, b.p_0G) && same(a.q_0b, b.q_0b) && same(a.v_b, b.v_b) &&
            same(a.w_b, b.w_b) && same(a.theta, b.theta) && same(a.prop_speed, b.prop_speed) &&
            same(a.current_variation, b.current_variation);
  for (std::size_t k = 0; k < 3; ++k) {
    eq = eq && same(a.motor[k].current, b.motor[k].current) && same(a.motor[k].speed, b.motor[k].speed);
  }
  return eq;
}

TEST(Plant, TwoRunsOfTheSameScenarioAreBitwiseIdentical) {
  TurningRun ra(1e-3, 4), rb(1e-3, 4);
  const PlantState a = ra.Run(5.0, true);
  const PlantState b = rb.Run(5.0, true);
  EXPECT_TRUE(BitwiseEqual(a, b));
  EXPECT_EQ(std::memcmp(&ra.last_w.R_sp, &rb.last_w.R_sp, sizeof(Mat3)), 0);
  EXPECT_EQ(ra.last_w.random.state, rb.last_w.random.state);
  EXPECT_NE(a.current_variation, Vec3::Zero());
}

TEST(Plant, HalvingTheStepChangesTheTurningTrajectoryByLessThanOnePercent) {
  const double t_end = 20.0;
  TurningRun run_coarse(2e-3, 8), run_fine(1e-3, 4), run_finer(5e-4, 2);
  const PlantState coarse = run_coarse.Run(t_end);
  const PlantState fine = run_fine.Run(t_end);
  const PlantState finer = run_finer.Run(t_end);
  const double path = run_fine.path_length;
  std::printf("path %.4f m, |p(2dt)-p(dt)| %.3g m, |p(dt)-p(dt/2)| %.3g m\n", path, (coarse.p_0G - fine.p_0G).norm(),
              (fine.p_0G - finer.p_0G).norm());
  ASSERT_GT(path, 10.0);
  EXPECT_LT((coarse.p_0G - fine.p_0G).norm(), 0.01 * path);
  EXPECT_LT((fine.p_0G - finer.p_0G).norm(), 0.01 * path);
  EXPECT_LT(std::abs(run_coarse.path_length - path), 0.01 * path);
  // the vehicle did turn (the test exercises the coupled motion)
  const EulerAngles e = EulerFromRotation(fine.q_0b.toRotationMatrix());
  EXPECT_GT(std::abs(e.heading) + std::abs(fine.w_b.y()), 0.1);
}

TEST(Plant, PositiveDeltaRTurnsLeftAndNegativeDeltaDPitchesNoseUp) {
  // math.md §1.4: M_y = +|PG| T cos δd sin δr (heading φ grows), M_z = −|PG| T sin δd.
  PlantConfig c;
  const PlantModel m = c.Build();
  for (const Deflection d : {Deflection{0.0, DegToRad(10.0)}, Deflection{DegToRad(-10.0), 0.0}}) {
    const IkResult ik = SolveThrustIk(m.wrist(), d, 0.0, 0.0);
    InitialConditions ic;
    ic.motor_q = ik.theta - m.wrist().theta_home();
    ic.prop_speed = 12.0;
    PlantRig r(c, ic);
    r.cmd.prop_speed = 12.0;
    ASSERT_EQ(r.RunSteps(500), StepStatus::kOk);
    const PlantOutputs& out = r.out;
    const Deflection used = DeflectionFromAxisBody(out.t_b);
    EXPECT_NEAR(used.delta_d, d.delta_d, 1e-9);
    EXPECT_NEAR(used.delta_r, d.delta_r, 1e-9);
    const EulerAngles e = EulerFromRotation(r.state.q_0b.toRotationMatrix());
    if (d.delta_r > 0.0) {
      EXPECT_GT(e.heading, 0.01);
      EXPECT_NEAR(out.moment_b.y(), c.hull.thrust_arm * out.thrust * std::sin(d.delta_r), 1e-9);
    } else {
      EXPECT_GT(e.pitch, 0.01);
      EXPECT_NEAR(out.moment_b.z(), -c.hull.thrust_arm * out.thrust * std::sin(d.delta_d), 1e-9);
    }
  }
}

TEST(Plant, NanVoltageIsReportedAsNonFiniteAndLeavesTheStateUntouched) {
  PlantConfig c;
  const PlantModel m = c.Build();
  PlantState s = MakeInitialState(m, {});
  PlantScratch w = MakeScratch(m, s);
  const PlantState before = s;
  ActuatorCommand cmd;
  cmd.motor_voltage = Vec3(0.0, std::nan(""), 0.0);
  EXPECT_EQ(StepPlant(m, cmd, s, w, nullptr), StepStatus::kNonFinite);
  EXPECT_TRUE(BitwiseEqual(s, before));
  cmd.motor_voltage.setZero();
  cmd.prop_speed = std::numeric_limits<double>::infinity();
  EXPECT_EQ(StepPlant(m, cmd, s, w, nullptr), StepStatus::kNonFinite);
}

TEST(Plant, AnExplodingStateIsReportedAsNonFinite) {
  PlantConfig c;
  const PlantModel m = c.Build();
  PlantState s = MakeInitialState(m, {});
  PlantScratch w = MakeScratch(m, s);
  s.w_b = Vec3(1e300, 0.0, 0.0);
  EXPECT_EQ(StepPlant(m, {}, s, w, nullptr), StepStatus::kNonFinite);
}

TEST(Plant, VoltageIsSaturatedAtTheLimit) {
  PlantRig r(PlantConfig{});
  r.cmd.motor_voltage = Vec3(100.0, -100.0, 3.0);
  ASSERT_EQ(r.RunSteps(1), StepStatus::kOk);
  EXPECT_EQ(r.out.motor_voltage, Vec3(24.0, -24.0, 3.0));
}

TEST(Plant, PropellerSpeedFollowsItsLagAndRateLimit) {
  PlantConfig c;
  c.propeller.rate_limit = 1e4;  // the top of its range, far above the lag's largest rate (100 rev/s^2)
  const PlantModel m = c.Build();
  PlantState s = MakeInitialState(m, {});
  PlantScratch w = MakeScratch(m, s);
  ActuatorCommand cmd;
  cmd.prop_speed = 10.0;
  ASSERT_EQ(RunSteps(m, cmd, s, w, 100), StepStatus::kOk);  // one time constant
  EXPECT_NEAR(s.prop_speed, 10.0 * (1.0 - std::exp(-1.0)), 1e-9);
  PlantConfig r;
  r.propeller.time_constant = 0.0;
  r.propeller.rate_limit = 50.0;
  const PlantModel mr = r.Build();
  PlantState sr = MakeInitialState(mr, {});
  PlantScratch srw = MakeScratch(mr, sr);
  ASSERT_EQ(RunSteps(mr, cmd, sr, srw, 100), StepStatus::kOk);  // 0.1 s at 50 rev/s²
  EXPECT_NEAR(sr.prop_speed, 5.0, 1e-9);
}

TEST(Plant, BuildListsEveryViolationWithItsKey) {
  PlantConfig c;
  c.hull.mass = -3.0;
  c.numerics.motor_integrator = MotorIntegrator::kSemiImplicitEuler;
  c.numerics.motor_substeps = 1;         // h = 1 ms > L/(20R) = 0.5 ms
  c.drives.static_friction_ratio = 0.5;  // below 1: stiction weaker than the Coulomb friction
  c.propeller.spin_direction = 0;
  try {
    (void)c.Build();
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("vehicle.mass"), std::string::npos) << what;
    EXPECT_NE(what.find("simulation.motor_substeps"), std::string::npos) << what;
    EXPECT_NE(what.find("drives.static_friction_ratio"), std::string::npos) << what;
    EXPECT_NE(what.find("propeller.spin_direction"), std::string::npos) << what;
  }
}

TEST(Plant, DefaultParametersBuildWithoutAStickBandAndAUserBandIsUsedAsGiven) {
  PlantConfig c;
  const PlantModel m = c.Build();
  EXPECT_EQ(m.stick_band(), 0.0);  // stops are located inside the sub-step instead
  c.drives.stick_band = 0.123;
  EXPECT_EQ(c.Build().stick_band(), 0.123);
  c.drives.stick_band = 1e-9;  // any band is consistent now: a stop can no longer be missed
  EXPECT_EQ(c.Build().stick_band(), 1e-9);
}

TEST(Plant, IdealSensorsReportTheState) {
  PlantConfig c;
  const PlantModel m = c.Build();
  InitialConditions ic;
  ic.heading = 0.4;
  ic.pitch = -0.2;
  ic.roll = 0.1;
  ic.speed = 1.2;
  ic.p_0G = Vec3(1.0, -2.0, 3.0);
  PlantState s = MakeInitialState(m, ic);
  PlantScratch w = MakeScratch(m, s);
  s.motor[1].speed = 50.0;
  const SensorData d = Measure(m, s, w, 2.5);
  EXPECT_EQ(d.t, 2.5);
  EXPECT_NEAR(d.heading, 0.4, 1e-12);
  EXPECT_NEAR(d.pitch, -0.2, 1e-12);
  EXPECT_NEAR(d.roll, 0.1, 1e-12);
  EXPECT_EQ(d.v_b, Vec3(1.2, 0.0, 0.0));
  EXPECT_EQ(d.p_0G, ic.p_0G);
  EXPECT_EQ(d.theta, m.wrist().theta_home());
  EXPECT_NEAR(d.theta_rate[1], 0.5, 1e-15);
}

TEST(Plant, ThrustAtTheControllersSpeedForAThrustDemandIsThatThrust) {
  // The controller inverts the open-water model (swan/wrist/thrust.hpp); the plant must agree.
  PlantConfig c;
  const PlantModel m = c.Build();
  const PropellerCoefficients coef{c.environment.water_density, c.propeller.diameter, c.propeller.k_t, c.propeller.k_q};
  for (const double demand : {-30.0, 5.0, 25.0, 100.0}) {
    const double n = PropellerSpeedForThrust(coef, demand);
    EXPECT_NEAR(CalcPropeller(m, n, 0.7).thrust, demand, 1e-12 * std::abs(demand));
  }
  // paper numbers (math.md §4.1): T = 100 N at n = 20.2 rev/s with Q_T ≈ 2.0 N·m
  EXPECT_NEAR(CalcPropeller(m, 20.2, 0.0).thrust, 100.0, 0.5);
  EXPECT_NEAR(CalcPropeller(m, 20.2, 0.0).torque, 2.0, 0.01);
  // with the advance-ratio model, inflow along t reduces thrust
  c.propeller.advance_ratio = true;
  const PlantModel ma = c.Build();
  EXPECT_LT(CalcPropeller(ma, 10.0, 1.0).thrust, CalcPropeller(ma, 10.0, 0.0).thrust);
  EXPECT_EQ(CalcPropeller(ma, 0.0, 1.0).thrust, 0.0);
}

TEST(Plant, TheCarriedJointTrigonometryStaysWithinRoundingOfCosAndSinOfTheJointAngles) {
  // StepPlant carries cos θ_i, sin θ_i by the angle-addition formula (three sincos saved per
  // step). Spin the duct for several turns with unequal voltages, so each joint moves by its own
  // increments, and compare with std::cos / std::sin of the state's θ after every step.
  PlantRig r(PlantConfig{});
  const PlantModel& m = r.model;
  const PlantState& s = r.state;
  const PlantScratch& w = r.scratch;
  double worst = 0.0;
  int carried = 0;
  for (int k = 0; k < 30000; ++k) {
    r.cmd.motor_voltage = Vec3(6.0, 6.0 + 0.5 * std::sin(0.9 * s.t), 6.0 - 0.5 * std::cos(1.3 * s.t));
    ASSERT_EQ(StepPlant(m, r.cmd, r.state, r.scratch, nullptr), StepStatus::kOk);
    for (int i = 0; i < 3; ++i) {
      worst = std::max({worst, std::abs(w.joint_trig.cos_theta[i] - std::cos(s.theta[i])),
                        std::abs(w.joint_trig.sin_theta[i] - std::sin(s.theta[i]))});
    }
    if (w.joint_trig.age > 0) ++carried;
  }
  EXPECT_GT((s.theta - m.wrist().theta_home()).cwiseAbs().minCoeff(), 4.0 * kPi);  // > 2 turns each
  EXPECT_GT(carried, 25000);  // the angle-addition path, not the direct one, did the work
  EXPECT_LT(worst, 1e-14);
}

TEST(Plant, TheDuctCounterRotatesToCancelTheScrewTorque) {
  // math.md §4.2: with σ̇ = −k_σ n the net propulsor roll torque on the hull vanishes.
  PlantConfig c;
  const PlantModel m = c.Build();
  const double n = 15.0;
  const double k_sigma = std::sqrt(m.torque_gain() / c.duct.k_d);
  const double sigma_rate = -k_sigma * n;
  const Mat3 J = CalcJacobian(m.wrist(), m.wrist().theta_home(), Mat3::Identity());
  const WristLoads L = CalcWristLoads(m, Mat3::Identity(), J.inverse(), Vec3::Constant(sigma_rate), Vec3::Zero());
  const PropellerForces f = CalcPropeller(m, n, 0.0);
  // roll moment on the hull: −s Q_T (screw) − m_s·t (wrist reaction, = Q_d at steady spin)
  const double roll = -c.propeller.spin_direction * f.torque - L.moment_s.z();
  EXPECT_NEAR(roll, 0.0, 1e-12);
}

}  // namespace
}  // namespace swan
