// The step-wise simulation API (swan/sim/step.hpp): RunScenario is a loop over Simulation, so a
// loop of Step() calls gives bitwise the same rows, metrics, status and counters; StepFor lands on
// the vehicle-period grid; Reset repeats a run bitwise and Reset(seed) changes the sensor noise;
// the accessors agree with each other; a run that ended stays ended.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "swan/sim/step.hpp"
#include "unit/sim/sim_test_util.hpp"

namespace swan {
namespace {

using swan::testing::CollectingSink;
using swan::testing::LoadPreset;

bool BitwiseEqual(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectSameRows(const std::vector<TelemetryRow>& a, const std::vector<TelemetryRow>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::memcmp(a[i].data(), b[i].data(), sizeof(double) * a[i].size()) != 0) {
      ADD_FAILURE() << what << ": row " << i << " differs";
      return;
    }
  }
}

void ExpectSameResult(const RunResult& a, const RunResult& b, const char* what) {
  EXPECT_EQ(a.status, b.status) << what;
  EXPECT_EQ(a.message, b.message) << what;
  EXPECT_TRUE(BitwiseEqual(a.sim_time, b.sim_time)) << what;
  EXPECT_EQ(a.plant_steps, b.plant_steps) << what;
  EXPECT_EQ(a.servo_ticks, b.servo_ticks) << what;
  EXPECT_EQ(a.vehicle_ticks, b.vehicle_ticks) << what;
  EXPECT_EQ(a.rows, b.rows) << what;
  EXPECT_EQ(a.failed_criteria, b.failed_criteria) << what;
  ASSERT_EQ(a.metrics.size(), b.metrics.size()) << what;
  for (std::size_t i = 0; i < a.metrics.size(); ++i) {
    EXPECT_EQ(a.metrics[i].name, b.metrics[i].name) << what;
    EXPECT_TRUE(BitwiseEqual(a.metrics[i].value, b.metrics[i].value)) << what << ": " << a.metrics[i].name;
  }
}

struct SteppedRun {
  std::vector<TelemetryRow> rows;
  RunResult result;
};

SteppedRun StepToTheEnd(const ScenarioModel& m) {
  SteppedRun run;
  CollectingSink sink;
  Simulation s(m, &sink);
  while (!s.done()) s.Step();
  run.result = s.Finish();
  run.rows = sink.rows;
  return run;
}

void ExpectStepLoopEqualsRunScenario(const char* preset, const std::vector<std::string>& overrides) {
  const ScenarioModel m = ScenarioModel::Build(LoadPreset(preset, overrides));
  CollectingSink sink;
  const RunResult reference = RunScenario(m, &sink);
  const SteppedRun stepped = StepToTheEnd(m);
  ExpectSameRows(sink.rows, stepped.rows, preset);
  ExpectSameResult(reference, stepped.result, preset);
  EXPECT_GT(stepped.rows.size(), 10u) << preset;
}

TEST(StepApi, AStepLoopGivesBitwiseTheRunOfRunScenarioOpenLoop) {
  ExpectStepLoopEqualsRunScenario("fig4_sine_comp", {"simulation.duration=10"});
}

TEST(StepApi, AStepLoopGivesBitwiseTheRunOfRunScenarioDocking) {
  ExpectStepLoopEqualsRunScenario("fig8_dock_plus90", {});
}

TEST(StepApi, AStepLoopGivesBitwiseTheRunOfRunScenarioPathOnTheFilter) {
  ExpectStepLoopEqualsRunScenario("fig11_path", {"sensors.profile=mems_nav"});
}

TEST(StepApi, AStepLoopGivesBitwiseTheRunOfRunScenarioOnEveryPaperScenario) {
  int n = 0;
  for (const Preset& p : PaperPresets()) {
    ExpectStepLoopEqualsRunScenario(std::string(p.name).c_str(), {});
    ++n;
  }
  EXPECT_GE(n, 14);
}

TEST(StepApi, StepForLandsOnTheVehiclePeriodGrid) {
  const ScenarioModel m = ScenarioModel::Build(LoadPreset("fig4_sine_comp", {"simulation.duration=5"}));
  const double dt = m.params.simulation.numerics.dt;
  const double period = static_cast<double>(m.vehicle_every) * dt;
  Simulation s(m);
  EXPECT_EQ(s.time(), 0.0);
  long periods = 0;
  for (const double seconds : {0.123, 0.4 * period, 0.6 * period, 2.0 * period, 0.0, -1.0, 1.2345}) {
    const long n = seconds > 0.0 ? std::lround(seconds / period) : 0;
    const long ticks_before = s.vehicle_ticks();
    const StepResult r = s.StepFor(seconds);
    periods += n;
    EXPECT_EQ(s.vehicle_ticks() - ticks_before, n) << seconds;
    EXPECT_EQ(s.plant_steps(), periods * m.vehicle_every) << seconds;
    EXPECT_EQ(s.time(), static_cast<double>(periods * m.vehicle_every) * dt) << seconds;
    EXPECT_EQ(r.time, s.time());
    EXPECT_FALSE(r.done);
  }
  // One Step is one period; StepFor past the end stops at the duration.
  s.Step();
  EXPECT_EQ(s.plant_steps(), (periods + 1) * m.vehicle_every);
  const StepResult end = s.StepFor(100.0);
  EXPECT_TRUE(end.done);
  EXPECT_EQ(end.status, RunStatus::kTimeUp);
  EXPECT_EQ(s.plant_steps(), m.total_steps);
}

TEST(StepApi, ResetGivesTheSameRunAgainBitwise) {
  const ScenarioModel m = ScenarioModel::Build(LoadPreset("fig8_dock_plus90", {"sensors.profile=mems_nav"}));
  CollectingSink first, second;
  Simulation s(m, &first);
  s.StepFor(7.3);  // a partial run, then again from the start
  s.set_sink(&second);
  s.Reset();
  while (!s.done()) s.Step();
  const RunResult again = s.Finish();
  const SteppedRun fresh = StepToTheEnd(m);
  ExpectSameRows(fresh.rows, second.rows, "after Reset");
  ExpectSameResult(fresh.result, again, "after Reset");
  // The scenario's own seed given explicitly is the same run too.
  CollectingSink third;
  s.set_sink(&third);
  s.Reset(m.params.sensors.seed);
  while (!s.done()) s.Step();
  ExpectSameResult(fresh.result, s.Finish(), "Reset(scenario seed)");
  ExpectSameRows(fresh.rows, third.rows, "Reset(scenario seed)");
}

TEST(StepApi, AnotherSensorSeedGivesAnotherRunWhenSensorsAreModelled) {
  const ScenarioModel m =
      ScenarioModel::Build(LoadPreset("fig8_dock_plus90", {"sensors.profile=mems_nav", "simulation.duration=20"}));
  Simulation s(m);
  s.StepFor(20.0);
  const PlantState a = s.state();
  const NavigationState est_a = s.estimate();
  s.Reset(m.params.sensors.seed + 1);
  s.StepFor(20.0);
  EXPECT_NE(s.estimate().p_0G, est_a.p_0G);
  EXPECT_NE(s.state().p_0G, a.p_0G);  // the controller flew on other estimates

  // With the ideal profile nothing in the sensors is random: the seed changes nothing.
  const ScenarioModel ideal = ScenarioModel::Build(LoadPreset("fig8_dock_plus90", {"simulation.duration=20"}));
  Simulation t(ideal);
  t.StepFor(20.0);
  const Vec3 p = t.state().p_0G;
  t.Reset(12345);
  t.StepFor(20.0);
  EXPECT_EQ(t.state().p_0G, p);
  EXPECT_THROW(t.Reset(-1), std::invalid_argument);
}

TEST(StepApi, TheAccessorsAgreeWithEachOther) {
  const ScenarioModel m = ScenarioModel::Build(LoadPreset("fig8_dock_plus90", {"simulation.duration=30"}));
  Simulation s(m);
  s.StepFor(12.0);
  // Ideal profile: the navigation solution is the truth, at every vehicle-period boundary.
  EXPECT_EQ(s.truth().p_0G, s.state().p_0G);
  EXPECT_EQ(s.estimate().p_0G, s.truth().p_0G);
  EXPECT_EQ(s.estimate().v_b, s.truth().v_b);
  EXPECT_EQ(s.estimate().heading, s.truth().heading);
  EXPECT_EQ(s.estimate().pitch, s.truth().pitch);
  EXPECT_EQ(s.estimate().roll, s.truth().roll);
  EXPECT_EQ(&s.estimate(), static_cast<const NavigationState*>(&s.sensors()));
  EXPECT_EQ(s.truth().t, s.time());
  EXPECT_EQ(s.sensors().t, s.time());
  EXPECT_EQ(s.sensors().theta, s.state().theta);  // no encoder noise in the ideal profile
  EXPECT_TRUE(std::isfinite(s.control().heading_ref));
  EXPECT_GT(s.state().prop_speed, 0.0);
  EXPECT_EQ(s.outputs().current_0, s.estimate().current_0);

  // mems_nav: the filter's estimate is close to the truth but not equal to it.
  const ScenarioModel n =
      ScenarioModel::Build(LoadPreset("fig8_dock_plus90", {"simulation.duration=30", "sensors.profile=mems_nav"}));
  Simulation f(n);
  f.StepFor(12.0);
  EXPECT_EQ(f.truth().p_0G, f.state().p_0G);
  EXPECT_NE(f.estimate().p_0G, f.truth().p_0G);
  EXPECT_LT((f.estimate().p_0G - f.truth().p_0G).norm(), 2.0);
  EXPECT_NE(f.estimate().heading, f.truth().heading);
  EXPECT_LT(std::abs(f.estimate().heading - f.truth().heading), 0.1);
  EXPECT_DOUBLE_EQ(f.last_samples().t,
                   f.time() - static_cast<double>(n.vehicle_every) * n.params.simulation.numerics.dt);
}

TEST(StepApi, AnEndedRunStaysEnded) {
  const ScenarioModel m = ScenarioModel::Build(LoadPreset("fig8_dock_plus90", {}));
  CollectingSink sink;
  Simulation s(m, &sink);
  StepResult r;
  while (!s.done()) r = s.Step();
  ASSERT_EQ(r.status, RunStatus::kCompleted);
  EXPECT_TRUE(r.done);
  EXPECT_LT(s.plant_steps(), m.total_steps);  // ended by the mission, inside a period
  const long steps = s.plant_steps();
  const double t = s.time();
  const Vec3 p = s.state().p_0G;
  for (int i = 0; i < 3; ++i) {
    const StepResult again = s.Step();
    EXPECT_EQ(again.status, RunStatus::kCompleted);
    EXPECT_TRUE(again.done);
    EXPECT_EQ(again.time, t);
    EXPECT_EQ(s.StepFor(5.0).time, t);
  }
  EXPECT_EQ(s.plant_steps(), steps);
  EXPECT_EQ(s.state().p_0G, p);
  const RunResult a = s.Finish();
  const std::size_t rows = sink.rows.size();
  const RunResult b = s.Finish();  // the same result, no second last row
  EXPECT_EQ(sink.rows.size(), rows);
  ExpectSameResult(a, b, "second Finish");
  EXPECT_EQ(s.status(), RunStatus::kCompleted);
}

TEST(StepApi, FinishingEarlyEndsTheRunWhereItIs) {
  const ScenarioModel m = ScenarioModel::Build(LoadPreset("fig4_sine_comp", {"simulation.duration=10"}));
  Simulation s(m);
  s.StepFor(2.0);
  EXPECT_EQ(s.status(), RunStatus::kTimeUp);  // the status Finish would give now
  const RunResult r = s.Finish();
  EXPECT_EQ(r.status, RunStatus::kTimeUp);
  EXPECT_DOUBLE_EQ(r.sim_time, 2.0);
  EXPECT_TRUE(s.done());
  EXPECT_EQ(s.Step().time, r.sim_time);
  // The same as a run whose duration ends there.
  const ScenarioModel two = ScenarioModel::Build(LoadPreset("fig4_sine_comp", {"simulation.duration=2"}));
  ExpectSameResult(RunScenario(two, nullptr), r, "early Finish");
}

// The example of docs/simulation.md, "Stepping a simulation yourself", verbatim.
RunResult DocsExample() {
  // --- docs example begin ---
  // #include "swan/io/presets.hpp"      // FindPreset
  // #include "swan/io/scenario_io.hpp"  // LoadScenarioText
  // #include "swan/sim/step.hpp"        // Simulation
  const swan::Preset* preset = swan::FindPreset("fig8_dock_plus90");
  const swan::ScenarioParams params =
      swan::LoadScenarioText(std::string(preset->yaml), "fig8_dock_plus90",
                             // a 30 s hold: on these sensors the 120 s default is not yet kept
                             {"sensors.profile=mems_nav", "mission.dock.hold=30"});
  const swan::ScenarioModel model = swan::ScenarioModel::Build(params);  // must outlive `sim`

  swan::Simulation sim(model);  // no telemetry sink: nothing is recorded
  double worst = 0.0;           // the largest position error of the filter [m]
  while (!sim.done()) {
    sim.Step();  // one vehicle period (10 ms here)
    const swan::Vec3 error = sim.estimate().p_0G - sim.state().p_0G;
    worst = std::max(worst, error.norm());
    if (sim.time() >= 60.0 && worst > 5.0) break;  // give up: Finish ends the run here
  }
  const swan::RunResult result = sim.Finish();  // metrics and criteria, as RunScenario returns
  std::printf("%s at t = %.2f s, worst position error %.3f m\n", std::string(swan::ToString(result.status)).c_str(),
              result.sim_time, worst);
  // --- docs example end ---
  return result;
}

TEST(StepApi, TheDocsExampleRuns) {
  const RunResult r = DocsExample();
  EXPECT_EQ(r.status, RunStatus::kCompleted);
  EXPECT_GT(r.plant_steps, 0);
}

}  // namespace
}  // namespace swan
