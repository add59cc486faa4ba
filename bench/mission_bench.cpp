// Whole-mission timings: a 120 s open-loop run at default fidelity and the paper's docking and
// Fig. 4 experiments, reported as wall time per run and real-time factor (sim s / wall s).
#include <benchmark/benchmark.h>

#include <string>

#include "swan/io/presets.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"
#include "swan/sim/simulation.hpp"

namespace {

swan::ScenarioModel ModelOf(const std::string& yaml, const std::string& name) {
  return swan::LoadAndBuildScenarioText(yaml, name, {});
}

void RunMission(benchmark::State& state, const swan::ScenarioModel& m) {
  double sim = 0.0;
  long steps = 0;
  for (auto _ : state) {
    const swan::RunResult r = swan::RunScenario(m, nullptr);
    sim += r.sim_time;
    steps += r.plant_steps;
    benchmark::DoNotOptimize(r.metrics.data());
  }
  state.counters["real_time_factor"] = benchmark::Counter(sim, benchmark::Counter::kIsRate);
  state.counters["plant_steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}

void BM_OpenLoop120s(benchmark::State& state) {
  static const swan::ScenarioModel m = ModelOf(
      "name: open_loop_120s\nmission: {type: open_loop}\nsimulation: {duration: 120}\n"
      "controller: {open_loop: {prop_mode: thrust, thrust0: 50, thrust1: 50, delta_r_deg: 5}}\n",
      "open_loop_120s");
  RunMission(state, m);
}
BENCHMARK(BM_OpenLoop120s)->Unit(benchmark::kMillisecond);

void BM_Preset(benchmark::State& state, const char* name) {
  const swan::Preset* p = swan::FindPreset(name);
  if (p == nullptr) {
    state.SkipWithError("no such preset");
    return;
  }
  const swan::ScenarioModel m = ModelOf(std::string(p->yaml), name);
  RunMission(state, m);
}
BENCHMARK_CAPTURE(BM_Preset, fig4_sine_comp, "fig4_sine_comp")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Preset, fig8_dock_plus90, "fig8_dock_plus90")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Preset, fig11_path, "fig11_path")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
