// SensorSuite::Sample and ApplyDrive must not allocate: count global operator new calls around
// many vehicle ticks and servo samples with every feature on (latency queues, dropout, outliers,
// bias walks, quantisation, encoders).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "swan/common/angles.hpp"
#include "swan/sim/sensors.hpp"

#include "support/allocation_counter.hpp"  // replaces operator new in this binary

using swan::testing::AllocationCount;

namespace swan {
namespace {

TEST(SensorAllocation, SampleAndApplyDriveNeverAllocate) {
  SensorParams p = SensorParams::Profile(SensorProfile::kMemsNav);  // fixes with latency, dropout, outliers
  p.ahrs.latency = 0.05;
  p.ahrs.dropout = 0.1;
  p.ahrs.pitch_bias = DegToRad(80.0);  // with the noise, pitch sometimes folds past the vertical
  p.ahrs.pitch_noise = DegToRad(5.0);
  p.dvl.latency = 0.2;
  p.dvl.outlier = 0.2;
  p.dvl.outlier_mps = 0.5;
  p.dvl.bias_walk_mps = 0.001;
  p.depth.latency = 0.1;
  p.depth.dropout = 0.1;
  p.depth.outlier = 0.2;
  p.depth.outlier_m = 1.0;
  p.depth.bias_walk_m = 0.001;
  p.fix.rate = 2.0;
  p.fix.latency = 1.5;  // several fixes in flight at once
  p.encoders.noise = DegToRad(0.01);
  p.encoders.resolution = DegToRad(0.01);
  SensorSuite suite(p, 0.01);
  SensorData truth;
  truth.pitch = DegToRad(9.5);
  truth.p_0G = Vec3(1.0, -3.0, 2.0);
  truth.v_b = Vec3(1.0, 0.0, 0.0);
  NavSamples s;
  long fresh[4] = {0, 0, 0, 0};
  double sum = 0.0;
  const long before = AllocationCount();
  for (long k = 0; k < 5000; ++k) {
    for (int servo = 0; servo < 5; ++servo) {
      SensorData x = truth;
      suite.ApplyDrive(x);
      sum += x.theta.sum();
    }
    suite.Sample(k, static_cast<double>(k) * 0.01, truth, s);
    fresh[0] += s.ahrs.fresh;
    fresh[1] += s.dvl.fresh;
    fresh[2] += s.depth.fresh;
    fresh[3] += s.fix.fresh;
    sum += s.ahrs.heading + s.ahrs.pitch + s.dvl.v_b.sum() + s.depth.depth + s.fix.p_0G.sum();
  }
  EXPECT_EQ(AllocationCount() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
  // The loop did exercise every sensor's queue.
  for (long f : fresh) EXPECT_GT(f, 50);
}

std::vector<double>* volatile escape = nullptr;  // the allocation below cannot be elided

// The check can fail: the counter sees an allocation.
TEST(SensorAllocation, TheCounterSeesAnAllocation) {
  const long before = AllocationCount();
  escape = new std::vector<double>(3);
  EXPECT_GT(AllocationCount() - before, 0);
  delete escape;
}

}  // namespace
}  // namespace swan
