// NavigationFilter::Update must not allocate, with every aid, outliers, forced fixes and replays.
#include <gtest/gtest.h>

#include <cmath>

#include "swan/nav/navigation_filter.hpp"
#include "unit/nav/nav_truth.hpp"

#include "support/allocation_counter.hpp"  // replaces operator new in this binary

using swan::testing::AllocationCount;

namespace swan {
namespace {

TEST(NavAllocation, UpdateNeverAllocates) {
  navtest::TruthRun run = navtest::MakeTruth(
      {.seed = 5, .duration = 60.0, .dvl_drop_start = 20.0, .dvl_drop_end = 30.0, .outlier_fix = 10});
  for (auto& st : run.steps) {  // a persistent jump late on exercises the forcing rule
    if (st.s.fix.fresh && st.s.fix.t > 40.0) st.s.fix.p_0G.x() += 30.0;
  }
  NavigationFilter nav(NavParams{});
  NavSamples first = run.steps.front().s;
  first.fix = {true, first.t, run.x0.p};
  const long before = AllocationCount();
  double sum = 0.0;
  sum += nav.Update(first, {}).p_0G.sum();  // starts itself from samples
  for (const auto& st : run.steps) sum += nav.Update(st.s, st.u).p_0G.sum();
  nav.Reset(navtest::GuessFromTruth(run.x0), 60.0);
  EXPECT_EQ(AllocationCount() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_GT(nav.counters().replays, 0);
  EXPECT_GT(nav.counters().fix_forced, 0);
}

}  // namespace
}  // namespace swan
