// Speed loop and the thrust → propeller-speed map.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "swan/control/speed.hpp"

namespace swan {
namespace {

TEST(PropSpeed, InvertsTheOpenWaterThrustLaw) {
  const VehicleModelParams m;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> thrust(-100.0, 100.0);
  const double scale = m.water_density * std::pow(m.prop_diameter, 4) * m.prop_kt;
  for (int i = 0; i < 200; ++i) {
    const double t = thrust(rng);
    const double n = PropSpeedForThrust(m, t);
    EXPECT_NEAR(scale * n * std::abs(n), t, 1e-9 * (1 + std::abs(t)));
  }
  EXPECT_NEAR(PropSpeedForThrust(m, 100.0), 20.2, 0.05);  // math.md §4.1
  EXPECT_NEAR(PropSpeedForThrust(m, 25.0), 10.1, 0.05);
}

TEST(SpeedController, ReachesTheSetPointOnTheQuadraticDragModelWithThrustEqualToDrag) {
  const VehicleModelParams m;
  SpeedController c(SpeedParams{}, m);
  double u = 0.0;
  const double mass = 85.3, v_ref = 1.2, dt = 0.01;
  SpeedOutput out;
  for (int k = 0; k < 6000; ++k) {
    out = c.Update(v_ref, u, dt);
    u += dt * (out.thrust - m.d2x * u * std::abs(u)) / mass;
  }
  EXPECT_NEAR(u, v_ref, 1e-6);
  EXPECT_NEAR(out.thrust, m.d2x * v_ref * v_ref, 1e-3);
}

TEST(SpeedController, ClampsToTheThrustLimitsAndBrakesWithReverseThrust) {
  SpeedParams p;
  SpeedController c(p, VehicleModelParams{});
  const SpeedOutput full = c.Update(3.0, 0.0, 0.01);
  EXPECT_DOUBLE_EQ(full.thrust, p.thrust_max);
  EXPECT_TRUE(full.saturated);
  c.Reset();
  const SpeedOutput brake = c.Update(0.0, 1.0, 0.01);
  EXPECT_DOUBLE_EQ(brake.thrust, -p.reverse_ratio * p.thrust_max);
  EXPECT_LT(brake.prop_speed, 0.0);
}

TEST(SpeedController, IntegratorDoesNotWindUpAgainstTheLimit) {
  SpeedController c(SpeedParams{}, VehicleModelParams{});
  for (int k = 0; k < 1000; ++k) static_cast<void>(c.Update(3.0, 0.0, 0.01));
  EXPECT_EQ(c.integral(), 0.0);
}

}  // namespace
}  // namespace swan
