// Scenario loading time for large and hostile files (issue 18): 1 MB and 10 MB of text in the
// shapes that used to be slow (many keys in one mapping, long waypoint lists, deep nesting) and a
// valid 1 MB scenario. Each file is loaded with LoadAndBuildScenario from disk, as `swan validate`
// does; a refusal (ConfigError) counts as the answer. Reported per load; the suite's pass/fail
// tests never look at these times (docs/reliability.md "Limits").
//   build/release/bench/load_bench --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "swan/common/error.hpp"
#include "swan/io/scenario_io.hpp"
#include "swan/sim/scenario.hpp"

namespace {

namespace fs = std::filesystem;

/// Text of about `bytes` bytes made by repeating `line(i)` after `head`.
template <class LineFn>
std::string Fill(std::size_t bytes, const std::string& head, LineFn line) {
  std::string t = head;
  for (std::size_t i = 0; t.size() < bytes; ++i) t += line(i);
  return t;
}

std::string ManyKeys(std::size_t bytes) {
  return Fill(bytes, "vehicle:\n", [](std::size_t i) { return "  key_" + std::to_string(i) + ": 1\n"; });
}

std::string LongWaypointList(std::size_t bytes) {
  return Fill(bytes, "mission:\n  type: waypoints\n  waypoints:\n    points:\n",
              [](std::size_t i) { return "      - [" + std::to_string(10 + i % 50) + ", 0, 0]\n"; });
}

std::string DeepNesting(std::size_t bytes) {
  return "vehicle:\n  inertia: " + std::string(bytes / 2, '[') + std::string(bytes / 2, ']') + "\n";
}

/// A scenario that loads: 5,000 waypoints written with full precision and a comment each.
std::string ValidMegabyte() {
  return Fill(1'000'000, "mission:\n  type: waypoints\n  waypoints:\n    points:\n", [](std::size_t i) {
    char line[200];
    std::snprintf(
        line, sizeof line, "      - [%.15f, %.15f, %.15f]  # waypoint %zu of a long survey, written out in full\n",
        20.0 + 3.0 * static_cast<double>(i % 1000) + 0.123456789012345, 0.0, 1e-3 * static_cast<double>(i), i);
    return std::string(line);
  });
}

void LoadFile(benchmark::State& state, const std::string& text, bool expect_valid) {
  const fs::path path = fs::temp_directory_path() / ("swan_load_bench_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path, std::ios::binary) << text;
  bool valid = false;
  for (auto _ : state) {
    try {
      const swan::ScenarioModel m = swan::LoadAndBuildScenario(path.string(), {});
      valid = true;
      benchmark::DoNotOptimize(&m);
    } catch (const swan::ConfigError& e) {
      valid = false;
      benchmark::DoNotOptimize(e.what());
    }
  }
  fs::remove(path);
  if (valid != expect_valid) state.SkipWithError(valid ? "loaded, expected a refusal" : "refused, expected a load");
  state.counters["bytes"] = static_cast<double>(text.size());
}

void BM_ManyKeys1MB(benchmark::State& s) { LoadFile(s, ManyKeys(1'000'000), false); }
void BM_ManyKeys10MB(benchmark::State& s) { LoadFile(s, ManyKeys(10'000'000), false); }
void BM_Waypoints1MB(benchmark::State& s) { LoadFile(s, LongWaypointList(1'000'000), false); }
void BM_Waypoints10MB(benchmark::State& s) { LoadFile(s, LongWaypointList(10'000'000), false); }
void BM_DeepNesting1MB(benchmark::State& s) { LoadFile(s, DeepNesting(1'000'000), false); }
void BM_ValidScenario1MB(benchmark::State& s) { LoadFile(s, ValidMegabyte(), true); }

BENCHMARK(BM_ManyKeys1MB)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ManyKeys10MB)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Waypoints1MB)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Waypoints10MB)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DeepNesting1MB)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ValidScenario1MB)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
