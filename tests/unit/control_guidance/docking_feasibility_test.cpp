// The preset-heading hold's feasibility in a current (math.md §6.8): the limit against its closed
// form, the geometry of the cross component and of the heading into the current, and the
// confidence rule.
#include <gtest/gtest.h>

#include <cmath>

#include "swan/common/angles.hpp"
#include "swan/control/docking_feasibility.hpp"

namespace swan {
namespace {

SensorData WithCurrent(const Vec3& c, const Vec3& sigma = Vec3::Zero()) {
  SensorData s;
  s.current_0 = c;
  s.sigma_current = sigma;
  return s;
}

TEST(PresetHoldPrediction, TheCrossLimitIsTheLateralDragThePacingCanPushAgainst) {
  DockParams d;
  VehicleModelParams v;
  // 0.4 N of pacing thrust on a hull turned by half the 3° tolerance against 125 kg/m of
  // cross-flow drag: d2y c² = 0.4 sin(1.5°).
  EXPECT_NEAR(PresetHoldCrossLimit(d, v), std::sqrt(0.4 * std::sin(DegToRad(1.5)) / 125.0), 1e-12);
  EXPECT_NEAR(PresetHoldCrossLimit(d, v), 0.00915, 5e-5);
  // Twice the tolerance steers twice as far; four times the drag halves the current.
  DockParams wide = d;
  wide.heading_tolerance = DegToRad(6.0);
  EXPECT_NEAR(PresetHoldCrossLimit(wide, v) / PresetHoldCrossLimit(d, v),
              std::sqrt(std::sin(DegToRad(3.0)) / std::sin(DegToRad(1.5))), 1e-12);
  VehicleModelParams draggy = v;
  draggy.d2y = 4.0 * v.d2y;
  EXPECT_NEAR(PresetHoldCrossLimit(d, draggy), 0.5 * PresetHoldCrossLimit(d, v), 1e-12);
}

TEST(PresetHoldPrediction, TheCrossComponentAndTheHeadingIntoTheCurrentFollowTheFrames) {
  const DockParams d;
  const VehicleModelParams v;
  // Heading +90° points along −Z0 (the docking plane is (X0, −Z0)); its left is −X0. Water flowing
  // towards +X0 is across it to the right, and the nose into it points along −X0: heading 180°.
  const PresetHoldPrediction p = PredictPresetHold(WithCurrent({0.05, 0.0, 0.0}), kPi / 2, d, v);
  EXPECT_TRUE(p.evaluated);
  EXPECT_NEAR(p.across, -0.05, 1e-12);
  EXPECT_NEAR(std::abs(WrapPi(p.into_heading - kPi)), 0.0, 1e-12);
  EXPECT_NEAR(p.change, kPi / 2, 1e-12);
  EXPECT_FALSE(p.feasible);
  // A current from dead ahead (towards +Z0 for heading +90°) has no cross component; the nose
  // into it is the final heading itself.
  const PresetHoldPrediction ahead = PredictPresetHold(WithCurrent({0.0, 0.0, 0.2}), kPi / 2, d, v);
  EXPECT_NEAR(ahead.across, 0.0, 1e-12);
  EXPECT_NEAR(ahead.change, 0.0, 1e-12);
  EXPECT_TRUE(ahead.feasible);
  // The vertical component does not count.
  EXPECT_TRUE(PredictPresetHold(WithCurrent({0.0, 0.3, 0.0}), kPi / 2, d, v).feasible);
}

TEST(PresetHoldPrediction, ItRefusesOnlyWhenTheEstimateIsConfidentlyBeyondTheLimit) {
  const DockParams d;
  const VehicleModelParams v;
  const double limit = PresetHoldCrossLimit(d, v);
  // With an exact estimate the limit itself decides.
  EXPECT_TRUE(PredictPresetHold(WithCurrent({0.99 * limit, 0.0, 0.0}), kPi / 2, d, v).feasible);
  EXPECT_FALSE(PredictPresetHold(WithCurrent({1.01 * limit, 0.0, 0.0}), kPi / 2, d, v).feasible);
  // 0.03 m/s across with a 1-sigma of 0.015 m/s could be a still-water estimate: not refused; the
  // same with 0.005 m/s is confidently beyond 0.009 m/s.
  const Vec3 c(0.03, 0.0, 0.0);
  EXPECT_TRUE(PredictPresetHold(WithCurrent(c, Vec3::Constant(0.015)), kPi / 2, d, v).feasible);
  const PresetHoldPrediction sure = PredictPresetHold(WithCurrent(c, Vec3::Constant(0.005)), kPi / 2, d, v);
  EXPECT_FALSE(sure.feasible);
  EXPECT_NEAR(sure.sigma, 0.005, 1e-12);  // across −X0 only the X0 sigma counts
}

}  // namespace
}  // namespace swan
