// Simulation::Step never allocates: the allocation count is the same before and after stepping a
// whole run (docking on the filter, 3-D path, a disturbed open-loop run), with a telemetry sink
// whose storage was reserved beforehand. The check can fail: an allocating sink is seen.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "support/allocation_counter.hpp"  // replaces operator new in this binary
#include "swan/sim/step.hpp"
#include "unit/sim/sim_test_util.hpp"

namespace swan {
namespace {

using swan::testing::AllocationCount;

/// Keeps rows in storage reserved before the run; optionally allocates once per row.
class ReservedSink final : public TelemetrySink {
 public:
  ReservedSink(std::size_t capacity, bool allocate_per_row) : allocate_(allocate_per_row) { rows.reserve(capacity); }
  void Write(const TelemetryRow& row) override {
    if (rows.size() < rows.capacity()) rows.push_back(row);
    if (allocate_) keep_ = std::make_unique<double>(row[0]);  // escapes: cannot be elided
  }
  std::vector<TelemetryRow> rows;

 private:
  bool allocate_;
  std::unique_ptr<double> keep_;
};

/// Allocations made by stepping `m` to its end (the constructor and Finish excluded).
long AllocationsWhileStepping(const ScenarioModel& m, bool allocating_sink, long* steps) {
  ReservedSink sink(static_cast<std::size_t>(m.total_steps / m.record_every) + 4, allocating_sink);
  Simulation s(m, &sink);
  const long before = AllocationCount();
  while (!s.done()) s.Step();
  const long after = AllocationCount();
  *steps = s.plant_steps();
  return after - before;
}

void ExpectNoAllocationInStep(const char* preset, const std::vector<std::string>& overrides) {
  const ScenarioModel m = ScenarioModel::Build(swan::testing::LoadPreset(preset, overrides));
  long steps = 0;
  EXPECT_EQ(AllocationsWhileStepping(m, false, &steps), 0) << preset;
  EXPECT_GT(steps, 1000) << preset;
}

TEST(StepAllocation, DockingOnTheFilterNeverAllocatesInStep) {
  ExpectNoAllocationInStep("fig8_dock_plus90", {"sensors.profile=mems_nav"});
}

TEST(StepAllocation, PathNeverAllocatesInStep) { ExpectNoAllocationInStep("fig11_path", {}); }

TEST(StepAllocation, DisturbedOpenLoopNeverAllocatesInStep) {
  ExpectNoAllocationInStep(
      "fig4_sine_comp", {"environment.current_sigma=[0.05, 0.05, 0.05]", "sensors.profile=mems_nav",
                         "sensors.encoders.resolution_deg=0.01",
                         "environment.current_profile=[[-10, 0.1, 0, 0], [0, 0.2, 0, 0]]", "simulation.duration=20"});
}

TEST(StepAllocation, VehicleAndDriveLevelCommandsNeverAllocate) {
  // The caller's set-points between steps, on the filter: Step and the accepted commands are free
  // of allocation (a refused command builds its message, which is allowed to allocate).
  const ScenarioModel m = ScenarioModel::Build(
      swan::testing::LoadPreset("fig8_dock_plus90", {"sensors.profile=mems_nav", "simulation.duration=20"}));
  Simulation vehicle(m, nullptr, ControlLevel::kVehicle);
  VehicleCommand c;
  c.prop_speed = 10.0;
  long before = AllocationCount();
  for (int i = 0; !vehicle.done(); ++i) {
    c.deflection.delta_r = 0.1 * std::sin(0.01 * i);
    vehicle.SetVehicleCommand(c);
    vehicle.Step();
  }
  EXPECT_EQ(AllocationCount() - before, 0);
  EXPECT_GT(vehicle.plant_steps(), 10000);
  Simulation drive(m, nullptr, ControlLevel::kDrive);
  ActuatorCommand u;
  before = AllocationCount();
  for (int i = 0; !drive.done(); ++i) {
    u.motor_voltage = Vec3::Constant(2.0 * std::sin(0.01 * i));
    drive.SetDriveCommand(u);
    drive.Step();
  }
  EXPECT_EQ(AllocationCount() - before, 0);
}

TEST(StepAllocation, TheCheckSeesAnAllocatingSink) {
  const ScenarioModel m = ScenarioModel::Build(swan::testing::LoadPreset("fig4_sine_comp", {"simulation.duration=5"}));
  long steps = 0;
  EXPECT_GT(AllocationsWhileStepping(m, true, &steps), 0);
}

}  // namespace
}  // namespace swan
