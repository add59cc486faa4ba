// Closed-loop checks of swan::sim: bitwise determinism, step-size convergence of the mission
// metrics, the scheduler's rate checks and the run limits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "swan/common/error.hpp"
#include "swan/io/presets.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"
#include "unit/sim/sim_test_util.hpp"

namespace swan {
namespace {

using testing::CollectingSink;
using testing::LoadPreset;

double MetricValue(const RunResult& r, std::string_view name) {
  for (const Metric& m : r.metrics) {
    if (m.name == name) return m.value;
  }
  ADD_FAILURE() << "no metric " << name;
  return std::nan("");
}

TEST(Simulation, TheSameScenarioGivesBitwiseIdenticalTelemetry) {
  // A run with a Gauss–Markov current (random numbers) and the duct loop active.
  ScenarioParams p =
      LoadPreset("wobble_duct", {"environment.current_sigma=[0.05, 0.02, 0.05]", "simulation.duration=8"});
  const ScenarioModel m = ScenarioModel::Build(p);
  CollectingSink a, b;
  const RunResult ra = RunScenario(m, &a);
  const RunResult rb = RunScenario(m, &b);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  ASSERT_GT(a.rows.size(), 100u);
  EXPECT_EQ(std::memcmp(a.rows.data(), b.rows.data(), a.rows.size() * sizeof(TelemetryRow)), 0);
  ASSERT_EQ(ra.metrics.size(), rb.metrics.size());
  for (std::size_t k = 0; k < ra.metrics.size(); ++k) {
    EXPECT_EQ(std::memcmp(&ra.metrics[k].value, &rb.metrics[k].value, sizeof(double)), 0) << ra.metrics[k].name;
  }
}

TEST(Simulation, AnotherSeedGivesAnotherCurrentRealisation) {
  // The determinism test above must be able to fail: the seed really changes the run.
  const std::vector<std::string> base{"environment.current_sigma=[0.05, 0.02, 0.05]", "simulation.duration=8"};
  std::vector<std::string> other = base;
  other.push_back("environment.seed=12345");
  CollectingSink a, b;
  RunScenario(ScenarioModel::Build(LoadPreset("wobble_duct", base)), &a);
  RunScenario(ScenarioModel::Build(LoadPreset("wobble_duct", other)), &b);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  EXPECT_NE(std::memcmp(a.rows.data(), b.rows.data(), a.rows.size() * sizeof(TelemetryRow)), 0);
}

/// Runs `name` at the default steps and with every integration step halved (plant step and
/// motor sub-step; the controller keeps its rates, so the control law is unchanged).
void ExpectConvergedMetrics(const char* name, const std::vector<std::string>& metrics) {
  const ScenarioParams coarse = LoadPreset(name);
  ScenarioParams fine = coarse;
  fine.simulation.numerics.dt = coarse.simulation.numerics.dt / 2.0;
  const RunResult rc = RunScenario(ScenarioModel::Build(coarse), nullptr);
  const RunResult rf = RunScenario(ScenarioModel::Build(fine), nullptr);
  for (const std::string& k : metrics) {
    const double c = MetricValue(rc, k), f = MetricValue(rf, k);
    EXPECT_GT(std::abs(f), 0.0) << name << ' ' << k;
    EXPECT_LT(std::abs(c - f), 0.01 * std::abs(f)) << name << ' ' << k << ": " << c << " vs " << f;
  }
}

TEST(Simulation, HalvingEveryStepChangesTheThrustAxisMetricsByLessThanOnePercent) {
  ExpectConvergedMetrics("fig4_sine_nocomp", {"axis_error_max_deg", "axis_error_rms_deg"});
}

TEST(Simulation, HalvingEveryStepChangesTheRollAndPathMetricsByLessThanOnePercent) {
  ExpectConvergedMetrics("wobble_noduct", {"roll_steady_mean_deg", "path_length_m", "final_x_m"});
}

TEST(Simulation, RatesThatAreNotWholeMultiplesOfThePlantStepAreRejected) {
  ScenarioParams p = LoadPreset("fig4_sine_comp");
  p.simulation.scheduler.vehicle_rate = 300.0;  // 1/(300 * 1e-3) is not a whole number
  try {
    ScenarioModel::Build(p, "x.yaml");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.violations().size(), 1u);
    EXPECT_EQ(e.violations()[0].key, "simulation.vehicle_rate");
  }
}

TEST(Simulation, TheWallClockLimitEndsALongRunWithItsStatus) {
  // A fake clock that advances 1 s per reading makes the test independent of the machine's
  // speed: the loop reads it once at the start and once every 1024 plant steps, so a 5.5 s limit
  // is crossed at the sixth check, after exactly 6 * 1024 steps.
  ScenarioParams p = LoadPreset("wobble_noduct");
  p.simulation.scheduler.duration = 1e5;
  p.simulation.scheduler.wall_time_limit = 5.5;
  double reading = 0.0;
  const WallClockFn fake = [&reading]() { return reading++; };
  const ScenarioModel m = ScenarioModel::Build(p);
  const RunResult r = RunScenario(m, nullptr, {}, fake);
  EXPECT_EQ(r.status, RunStatus::kWallTimeout);
  EXPECT_EQ(r.plant_steps, 6 * 1024);
  EXPECT_DOUBLE_EQ(r.sim_time, 6 * 1024 * p.simulation.numerics.dt);
  EXPECT_DOUBLE_EQ(r.wall_time, 7.0);  // the final reading, for RunResult::wall_time
  EXPECT_NE(r.message.find("wall-clock"), std::string::npos);

  // The same clock with a limit it never reaches in a short run: the run is not cut.
  ScenarioParams q = p;
  q.simulation.scheduler.duration = 2.0;
  q.simulation.scheduler.wall_time_limit = 1e6;
  reading = 0.0;
  const RunResult full = RunScenario(ScenarioModel::Build(q), nullptr, {}, fake);
  EXPECT_EQ(full.status, RunStatus::kTimeUp);
  EXPECT_DOUBLE_EQ(full.sim_time, 2.0);
}

TEST(Simulation, TelemetryHasTheRecordRateAndEndsOnTheFinalState) {
  ScenarioParams p = LoadPreset("fig4_sine_comp");
  p.simulation.scheduler.duration = 2.0;
  p.simulation.scheduler.record_rate = 20.0;
  CollectingSink s;
  const RunResult r = RunScenario(ScenarioModel::Build(p), &s);
  ASSERT_EQ(s.rows.size(), 41u);  // t = 0, 0.05, ..., 2.0
  EXPECT_EQ(r.rows, 41);
  EXPECT_DOUBLE_EQ(s.rows.front()[static_cast<int>(Col::kT)], 0.0);
  EXPECT_NEAR(s.rows.back()[static_cast<int>(Col::kT)], 2.0, 1e-12);
  EXPECT_EQ(r.plant_steps, 2000);
  EXPECT_EQ(r.vehicle_ticks, 200);
}

}  // namespace
}  // namespace swan

namespace swan {
namespace {

TEST(Simulation, ANumericallyUnstableSetupStopsAsDivergedAndKeepsItsTelemetry) {
  // Explicit (semi-implicit Euler) integration of a very stiff roll damper: k dt / J = 50 >> 2.
  ScenarioParams p =
      LoadPreset("wobble_noduct", {"vehicle.roll_damping_linear=100000",
                                   "simulation.hull_integrator=semi_implicit_euler", "simulation.duration=5"});
  CollectingSink s;
  const RunResult r = RunScenario(ScenarioModel::Build(p), &s);
  EXPECT_EQ(r.status, RunStatus::kDiverged);
  EXPECT_LT(r.sim_time, 1.0);
  EXPECT_NE(r.message.find("t = "), std::string::npos) << r.message;
  ASSERT_GE(s.rows.size(), 2u);  // the initial row and the last state before the stop
  EXPECT_DOUBLE_EQ(s.rows.back()[static_cast<int>(Col::kT)], r.sim_time);
  // The same setup with RK4 stays stable: the divergence comes from the integrator, not the model.
  p.simulation.numerics.hull_integrator = HullIntegrator::kRk4;
  p.vehicle.roll_damping_linear = 100.0;
  EXPECT_EQ(RunScenario(ScenarioModel::Build(p), nullptr).status, RunStatus::kTimeUp);
}

}  // namespace
}  // namespace swan
