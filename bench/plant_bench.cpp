// Plant cost: one StepPlant at default fidelity, one drive sub-step, one hull derivative, and one
// simulated second. Target: a simulated second in ≤ 500 µs of CPU (≥ 2000× real time).
#include <benchmark/benchmark.h>

#include <cmath>

#include "swan/plant/plant.hpp"

namespace {

using namespace swan;

PlantModel DefaultModel(MotorIntegrator integrator = MotorIntegrator::kExact,
                        int substeps = PlantNumerics{}.motor_substeps) {
  PlantNumerics num;
  num.motor_integrator = integrator;
  num.motor_substeps = substeps;
  EnvironmentParams env;
  env.current = Vec3(0.2, 0.0, 0.1);
  env.current_sigma = Vec3(0.02, 0.01, 0.02);
  return PlantModel::Build({}, {}, {}, {}, env, num, WristModel::Build({}));
}

/// A working point with everything active: tilted thrust axis, screw running, drives moving
/// (duct spinning), friction and coupling on.
PlantState WorkingState(const PlantModel& m) {
  const IkResult ik = SolveThrustIk(m.wrist(), {DegToRad(-8.0), DegToRad(12.0)}, 0.0, 0.0);
  InitialConditions ic;
  ic.motor_q = ik.theta - m.wrist().theta_home();
  ic.speed = 1.0;
  ic.prop_speed = 12.0;
  return MakeInitialState(m, ic);
}

ActuatorCommand WorkingCommand() {
  ActuatorCommand cmd;
  cmd.prop_speed = 12.0;
  cmd.motor_voltage = Vec3(-6.0, -6.2, -5.8);
  return cmd;
}

void BM_StepPlant(benchmark::State& st, MotorIntegrator integrator, int substeps) {
  const PlantModel m = DefaultModel(integrator, substeps);
  PlantState s = WorkingState(m);
  PlantScratch w = MakeScratch(m, s);
  const PlantState s0 = s;
  const PlantScratch w0 = w;
  const ActuatorCommand cmd = WorkingCommand();
  PlantOutputs out;
  int k = 0;
  for (auto _ : st) {
    if (StepPlant(m, cmd, s, w, &out) != StepStatus::kOk || ++k == 2000) {  // stay near the working point
      s = s0;
      w = w0;
      k = 0;
    }
    benchmark::DoNotOptimize(s);
  }
  st.counters["sim_s_per_cpu_s"] =
      benchmark::Counter(static_cast<double>(st.iterations()) * m.numerics().dt, benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_StepPlant, exact_1_substep_default, MotorIntegrator::kExact, 1);
BENCHMARK_CAPTURE(BM_StepPlant, exact_2_substeps, MotorIntegrator::kExact, 2);
BENCHMARK_CAPTURE(BM_StepPlant, exact_4_substeps, MotorIntegrator::kExact, 4);
BENCHMARK_CAPTURE(BM_StepPlant, rk4_20_substeps, MotorIntegrator::kRk4, 20);
BENCHMARK_CAPTURE(BM_StepPlant, semi_implicit_euler_20_substeps, MotorIntegrator::kSemiImplicitEuler, 20);

void BM_DriveSubStep(benchmark::State& st, MotorIntegrator integrator) {
  const PlantModel m = DefaultModel(integrator, 20);
  MotorState ms{0.0, 0.0, false};
  double u = 6.0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(StepDrive(m, u, 1e-3, ms));
    if (ms.speed > 200.0) u = -6.0;
    if (ms.speed < -200.0) u = 6.0;
  }
}
BENCHMARK_CAPTURE(BM_DriveSubStep, exact, MotorIntegrator::kExact);
BENCHMARK_CAPTURE(BM_DriveSubStep, rk4, MotorIntegrator::kRk4);
BENCHMARK_CAPTURE(BM_DriveSubStep, semi_implicit_euler, MotorIntegrator::kSemiImplicitEuler);

void BM_HullDerivative(benchmark::State& st) {
  const PlantModel m = DefaultModel();
  HullState x;
  x.q_0b = Quat(RotationFromEuler({0.3, 0.1, -0.05}));
  x.v_b = Vec3(1.0, 0.05, -0.1);
  x.w_b = Vec3(0.01, 0.2, -0.1);
  Vec6 tau;
  tau << 25.0, 1.0, 2.0, -0.5, 1.0, 0.3;
  const Vec3 current(0.2, 0.0, 0.1);
  for (auto _ : st) {
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(CalcHullDerivative(m, x, tau, current));
  }
}
BENCHMARK(BM_HullDerivative);

void BM_WristFkWarm(benchmark::State& st) {
  const PlantModel m = DefaultModel();
  PlantState s = WorkingState(m);
  Vec3 theta = s.theta;
  const Mat3 guess = MakeScratch(m, s).R_sp;
  double phase = 0.0;
  for (auto _ : st) {
    phase += 1e-3;
    theta[0] = s.theta[0] + 0.01 * std::sin(phase);
    benchmark::DoNotOptimize(SolveFk(m.wrist(), theta, &guess));
  }
}
BENCHMARK(BM_WristFkWarm);

void BM_SimulatedSecond(benchmark::State& st) {
  const PlantModel m = DefaultModel();
  const PlantState s0 = WorkingState(m);
  const PlantScratch w0 = MakeScratch(m, s0);
  const ActuatorCommand cmd = WorkingCommand();
  for (auto _ : st) {
    PlantState s = s0;
    PlantScratch w = w0;
    for (int k = 0; k < 1000; ++k) {
      if (StepPlant(m, cmd, s, w, nullptr) != StepStatus::kOk) st.SkipWithError("step failed");
    }
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_SimulatedSecond)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
