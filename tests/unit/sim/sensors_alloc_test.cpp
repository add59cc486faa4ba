// SensorModel::Apply must not allocate: count global operator new calls around many samples.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "swan/common/angles.hpp"
#include "swan/sim/sensors.hpp"

#include "support/allocation_counter.hpp"  // replaces operator new in this binary

using swan::testing::AllocationCount;

namespace swan {
namespace {

TEST(SensorAllocation, ApplyNeverAllocates) {
  SensorParams p;
  p.heading_noise = p.pitch_noise = p.roll_noise = DegToRad(0.5);
  p.heading_bias = DegToRad(1.0);
  p.pitch_bias = DegToRad(80.0);  // with the noise, pitch sometimes folds past the vertical
  p.rate_noise_deg_s = 0.3;
  p.rate_bias_deg_s = Vec3(0.1, 0.2, 0.3);
  p.encoder_noise = DegToRad(0.01);
  p.encoder_resolution = DegToRad(0.01);
  p.position_noise_m = 0.2;
  p.velocity_noise_mps = 0.01;
  SensorModel m(p);
  SensorData d;
  d.pitch = DegToRad(9.5);
  const long before = AllocationCount();
  double sum = 0.0;
  for (int k = 0; k < 5000; ++k) {
    SensorData x = d;
    m.Apply(x);
    sum += x.heading + x.pitch + x.theta.sum() + x.p_0G.sum();
  }
  EXPECT_EQ(AllocationCount() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace swan
