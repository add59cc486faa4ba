// The navigation filter (docs/navigation.md): one 100 Hz Update with the AHRS only, with a DVL
// sample, with a depth sample, with a 0.5 s late fix (rewind + 50-step replay), and the real mix
// (AHRS 100 Hz, depth 10 Hz, DVL 5 Hz, fix 1 Hz late by 0.5 s) per update and per simulated second.
// The sample stream comes from the seeded truth generator of the nav tests.
#include <benchmark/benchmark.h>

#include <vector>

#include "../tests/unit/nav/nav_truth.hpp"
#include "swan/nav/navigation_filter.hpp"

namespace {

enum class Mix { kAhrsOnly, kDvl, kDepth, kFix, kReal };

std::vector<swan::navtest::TruthStep> Stream(Mix mix, swan::navtest::TruthRun& run) {
  run = swan::navtest::MakeTruth({.seed = 9, .duration = 60.0});
  std::vector<swan::navtest::TruthStep> s = run.steps;
  for (std::size_t k = 0; k < s.size(); ++k) {
    auto& x = s[k].s;
    if (mix == Mix::kReal) continue;
    x.dvl.fresh = x.depth.fresh = x.fix.fresh = false;
    const auto& truth = s[k].x;
    if (mix == Mix::kDvl) x.dvl = {true, x.t, x.dvl.fresh ? x.dvl.v_b : truth.v};
    if (mix == Mix::kDepth) x.depth = {true, x.t, -truth.p.y()};
    if (mix == Mix::kFix && k >= 50) x.fix = {true, s[k - 50].s.t, s[k - 50].x.p};
  }
  return s;
}

void BM_NavUpdate(benchmark::State& state, Mix mix) {
  swan::navtest::TruthRun run;
  const std::vector<swan::navtest::TruthStep> stream = Stream(mix, run);
  swan::NavigationFilter nav(swan::NavParams{});
  auto restart = [&] {
    swan::NavigationState g = swan::navtest::GuessFromTruth(run.x0);
    nav.Reset(g, 0.0, run.x0.b);
  };
  restart();
  std::size_t k = 0;
  for (auto _ : state) {
    if (k == stream.size()) {
      state.PauseTiming();
      restart();
      k = 0;
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(nav.Update(stream[k].s, stream[k].u));
    ++k;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["replay_steps_per_update"] =
      benchmark::Counter(static_cast<double>(nav.counters().replay_steps) / static_cast<double>(state.iterations()));
}
BENCHMARK_CAPTURE(BM_NavUpdate, ahrs_only, Mix::kAhrsOnly);
BENCHMARK_CAPTURE(BM_NavUpdate, with_dvl, Mix::kDvl);
BENCHMARK_CAPTURE(BM_NavUpdate, with_depth, Mix::kDepth);
BENCHMARK_CAPTURE(BM_NavUpdate, with_late_fix_replay, Mix::kFix);
BENCHMARK_CAPTURE(BM_NavUpdate, real_mix, Mix::kReal);

/// One simulated second of the real mix: 100 updates.
void BM_NavSimulatedSecond(benchmark::State& state) {
  swan::navtest::TruthRun run;
  const std::vector<swan::navtest::TruthStep> stream = Stream(Mix::kReal, run);
  swan::NavigationFilter nav(swan::NavParams{});
  std::size_t k = 0;
  nav.Reset(swan::navtest::GuessFromTruth(run.x0), 0.0, run.x0.b);
  for (auto _ : state) {
    if (k + 100 > stream.size()) {
      state.PauseTiming();
      nav.Reset(swan::navtest::GuessFromTruth(run.x0), 0.0, run.x0.b);
      k = 0;
      state.ResumeTiming();
    }
    for (int i = 0; i < 100; ++i, ++k) benchmark::DoNotOptimize(nav.Update(stream[k].s, stream[k].u));
  }
}
BENCHMARK(BM_NavSimulatedSecond);

}  // namespace

BENCHMARK_MAIN();
