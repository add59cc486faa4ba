// The whole mission loop must not allocate once it has started: every telemetry row and every
// progress call inside RunScenario sees the same allocation count, from the first in-loop call
// to the last. Covers the closed-loop missions (docking legs, braking, hold; 3-D path) and a
// disturbed open-loop run (Gauss–Markov current, current profile, sensor noise).
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "support/allocation_counter.hpp"  // replaces operator new in this binary
#include "unit/sim/sim_test_util.hpp"

namespace swan {
namespace {

using swan::testing::AllocationCount;

/// Remembers the allocation count at every row, in storage reserved before the run.
/// With `allocate_per_row`, it also allocates once per row (to show the check can fail).
class CountingSink final : public TelemetrySink {
 public:
  CountingSink(std::size_t capacity, bool allocate_per_row) : allocate_(allocate_per_row) { counts.reserve(capacity); }
  void Write(const TelemetryRow& row) override {
    if (counts.size() < counts.capacity()) counts.push_back(AllocationCount());
    if (allocate_) keep_ = std::make_unique<double>(row[0]);  // escapes: cannot be elided
  }
  std::vector<long> counts;

 private:
  bool allocate_;
  std::unique_ptr<double> keep_;
};

struct LoopCounts {
  std::vector<long> rows, progress;
  RunResult result;
};

LoopCounts RunCounting(const ScenarioModel& m, bool allocating_sink = false) {
  LoopCounts c;
  const std::size_t rows = static_cast<std::size_t>(m.total_steps / m.record_every) + 4;
  CountingSink sink(rows, allocating_sink);
  c.progress.reserve(static_cast<std::size_t>(m.total_steps / 1024) + 4);
  std::vector<long>* progress = &c.progress;
  const ProgressFn fn = [progress](double) {
    if (progress->size() < progress->capacity()) progress->push_back(AllocationCount());
  };
  c.result = RunScenario(m, &sink, fn);
  c.rows = sink.counts;
  return c;
}

void ExpectNoAllocationInLoop(const char* preset, const std::vector<std::string>& overrides) {
  const ScenarioModel m = ScenarioModel::Build(swan::testing::LoadPreset(preset, overrides));
  const LoopCounts c = RunCounting(m);
  ASSERT_GE(c.progress.size(), 10u) << preset;
  ASSERT_GE(c.rows.size(), 10u) << preset;
  // The first row is written before the loop and the last one may come after it: compare the
  // rows in between with the progress calls, which only happen inside the loop.
  const long first = c.progress.front();
  EXPECT_EQ(c.progress.back(), first) << preset << ": the loop allocated between progress calls";
  for (std::size_t k = 1; k + 1 < c.rows.size(); ++k) {
    EXPECT_EQ(c.rows[k], first) << preset << ": allocation before telemetry row " << k;
    if (c.rows[k] != first) break;
  }
  std::printf("%s: status %s, %ld plant steps, %zu rows, no allocation in the loop\n", preset,
              std::string(ToString(c.result.status)).c_str(), c.result.plant_steps, c.rows.size());
}

TEST(MissionAllocation, DockingLoopNeverAllocates) {
  ExpectNoAllocationInLoop("fig8_dock_plus90", {"simulation.record_rate=50"});
}

TEST(MissionAllocation, PathLoopNeverAllocates) {
  ExpectNoAllocationInLoop("fig11_path", {"simulation.record_rate=50"});
}

TEST(MissionAllocation, DisturbedRunNeverAllocates) {
  ExpectNoAllocationInLoop(
      "fig4_sine_comp", {"environment.current_sigma=[0.05, 0.05, 0.05]", "sensors.profile=mems_nav",
                         "sensors.encoders.resolution_deg=0.01",
                         "environment.current_profile=[[-10, 0.1, 0, 0], [0, 0.2, 0, 0]]", "simulation.duration=20"});
}

// The check can fail: one allocation per telemetry row is seen between the progress calls.
TEST(MissionAllocation, TheCheckSeesAnAllocatingSink) {
  const ScenarioModel m = ScenarioModel::Build(swan::testing::LoadPreset("fig4_sine_comp", {"simulation.duration=5"}));
  const LoopCounts c = RunCounting(m, /*allocating_sink=*/true);
  ASSERT_GE(c.progress.size(), 2u);
  EXPECT_GT(c.progress.back() - c.progress.front(), 0);
  EXPECT_GT(c.rows[2] - c.rows[1], 0);
}

}  // namespace
}  // namespace swan
