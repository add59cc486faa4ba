// StepPlant must not allocate: count global operator new calls around a stretch of steps.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "unit/plant/plant_test_util.hpp"

#include "support/allocation_counter.hpp"  // replaces operator new in this binary

using swan::testing::AllocationCount;

namespace swan {
namespace {

TEST(PlantAllocation, StepPlantNeverAllocates) {
  test::PlantConfig c;
  c.environment.current_sigma = Vec3(0.1, 0.1, 0.1);
  const PlantModel m = c.Build();
  PlantState s = MakeInitialState(m, {});
  PlantScratch w = MakeScratch(m, s);
  ActuatorCommand cmd;
  cmd.prop_speed = 12.0;
  cmd.motor_voltage = Vec3(3.0, -2.0, 1.0);
  PlantOutputs out;
  const long before = AllocationCount();
  for (int k = 0; k < 2000; ++k) {
    (void)StepPlant(m, cmd, s, w, &out);
    (void)Measure(m, s, w, s.t);
  }
  EXPECT_EQ(AllocationCount() - before, 0);
}

TEST(PlantAllocation, StepPlantWithADepthProfileOfTheCurrentNeverAllocates) {
  test::PlantConfig c;
  c.hull.buoyancy_ratio = 0.98;  // sinks through the rows
  c.environment.current_profile = {Vec4(-5.0, 0.2, 0.0, 0.1), Vec4(-1.0, 0.0, 0.05, 0.0), Vec4(2.0, -0.1, 0.0, 0.0)};
  test::PlantRig r(c);
  r.cmd.prop_speed = 12.0;
  const long before = AllocationCount();
  for (int k = 0; k < 2000; ++k) (void)StepPlant(r.model, r.cmd, r.state, r.scratch, &r.out);
  EXPECT_EQ(AllocationCount() - before, 0);
  EXPECT_NE(r.out.current_0, Vec3::Zero());
}

}  // namespace
}  // namespace swan
