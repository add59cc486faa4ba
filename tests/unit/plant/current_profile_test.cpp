// environment.current_profile: interpolation against hand-computed values, the drift of an
// unpowered vehicle at two depths against the closed form of quadratic drag, and validation.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "swan/common/error.hpp"
#include "unit/plant/plant_test_util.hpp"

namespace swan {
namespace {

using test::PlantConfig;
using test::RunSteps;

// Rows (y, cx, cy, cz): world height of G [m], extra current [m/s].
const std::vector<Vec4> kRows{Vec4(-10.0, 0.3, 0.0, 0.1), Vec4(-2.0, -0.1, 0.05, 0.3), Vec4(5.0, 0.0, 0.0, -0.2)};

TEST(CurrentProfile, GivesEachRowsValueExactlyAtItsHeight) {
  for (const Vec4& r : kRows) {
    const Vec3 c = CalcCurrentProfile(kRows, r[0]);
    EXPECT_EQ(c, Vec3(r[1], r[2], r[3])) << "y = " << r[0];
  }
}

TEST(CurrentProfile, IsLinearBetweenRows) {
  // A quarter of the way from y = -10 to y = -2, and half way from -2 to 5 (values by hand).
  const Vec3 quarter = CalcCurrentProfile(kRows, -8.0);
  EXPECT_NEAR(quarter.x(), 0.2, 1e-15);
  EXPECT_NEAR(quarter.y(), 0.0125, 1e-15);
  EXPECT_NEAR(quarter.z(), 0.15, 1e-15);
  const Vec3 half = CalcCurrentProfile(kRows, 1.5);
  EXPECT_NEAR(half.x(), -0.05, 1e-15);
  EXPECT_NEAR(half.y(), 0.025, 1e-15);
  EXPECT_NEAR(half.z(), 0.05, 1e-15);
  // Piecewise linear: the midpoint of two heights inside one segment gets the mean value.
  for (double y0 = -9.5; y0 < 4.0; y0 += 0.75) {
    const double y1 = y0 + 0.4;
    if ((y0 < -2.0) != (y1 < -2.0)) continue;  // straddles a row
    const Vec3 mid = CalcCurrentProfile(kRows, 0.5 * (y0 + y1));
    const Vec3 mean = 0.5 * (CalcCurrentProfile(kRows, y0) + CalcCurrentProfile(kRows, y1));
    EXPECT_LT((mid - mean).norm(), 1e-15) << y0;
  }
}

TEST(CurrentProfile, HoldsTheEndRowsBeyondTheTableAndIsZeroWithoutRows) {
  EXPECT_EQ(CalcCurrentProfile(kRows, -10.001), Vec3(0.3, 0.0, 0.1));
  EXPECT_EQ(CalcCurrentProfile(kRows, -1e6), Vec3(0.3, 0.0, 0.1));
  EXPECT_EQ(CalcCurrentProfile(kRows, 5.001), Vec3(0.0, 0.0, -0.2));
  EXPECT_EQ(CalcCurrentProfile(kRows, 1e6), Vec3(0.0, 0.0, -0.2));
  const std::vector<Vec4> one{Vec4(3.0, 0.1, 0.2, 0.3)};
  for (double y : {-50.0, 3.0, 50.0}) EXPECT_EQ(CalcCurrentProfile(one, y), Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(CalcCurrentProfile({}, 1.0), Vec3::Zero());
}

TEST(CurrentProfile, AnUnpoweredVehicleDriftsToTheProfileCurrentOfItsDepth) {
  // No vertical current in these rows, so the neutral vehicle keeps its depth and each world
  // axis obeys (m + m_a) u̇_r = −d2 u_r|u_r| from u_r(0) = −c: u_r = −c / (1 + k |c| t),
  // k = d2 / (m + m_a). The constant environment.current adds to the profile.
  PlantConfig c;
  c.environment.current = Vec3(0.05, 0.0, 0.0);
  c.environment.current_profile = {Vec4(-10.0, 0.3, 0.0, 0.1), Vec4(-2.0, -0.1, 0.0, 0.3)};
  const PlantModel m = c.Build();
  struct Case {
    double y;
    Vec3 water;  // expected total current there, by hand
  };
  // y = -8: a quarter of the way from the first row to the second; y = -20: below the table.
  for (const Case& k : {Case{-8.0, Vec3(0.05 + 0.2, 0.0, 0.15)}, Case{-20.0, Vec3(0.05 + 0.3, 0.0, 0.1)}}) {
    SCOPED_TRACE(k.y);
    InitialConditions ic;
    ic.p_0G = Vec3(0.0, k.y, 0.0);
    PlantState s = MakeInitialState(m, ic);
    PlantScratch w = MakeScratch(m, s);
    PlantOutputs out;
    ASSERT_EQ(RunSteps(m, {}, s, w, 1, &out), StepStatus::kOk);
    EXPECT_LT((out.current_0 - k.water).norm(), 1e-15);
    ASSERT_EQ(RunSteps(m, {}, s, w, 299999, &out), StepStatus::kOk);  // 300 s
    const double t = s.t;
    const Vec3 v_0 = s.q_0b * s.v_b;  // over ground, world axes
    const Vec3 d2(c.hull.d2x, c.hull.d2y, c.hull.d2z);
    for (int a = 0; a < 3; ++a) {
      const double cur = k.water[a];
      const double kk = d2[a] / (c.hull.mass + c.hull.added_mass[a]);
      EXPECT_NEAR(v_0[a], cur - cur / (1.0 + kk * std::abs(cur) * t), 1e-5) << "axis " << a;
    }
    EXPECT_NEAR(s.p_0G.y(), k.y, 1e-9);
    // The relative speed has fallen to a few percent of the current (zero in the limit).
    EXPECT_LT((v_0 - k.water).norm(), 0.05 * k.water.norm());
    EXPECT_LT(s.w_b.norm(), 1e-12);
  }
}

TEST(CurrentProfile, TheStepUsesTheProfileAtTheCurrentHeightOfASinkingVehicle) {
  PlantConfig c;
  c.hull.buoyancy_ratio = 0.97;  // sinks through the table
  c.environment.current_profile = kRows;
  const PlantModel m = c.Build();
  InitialConditions ic;
  ic.p_0G = Vec3(0.0, -1.0, 0.0);
  PlantState s = MakeInitialState(m, ic);
  PlantScratch w = MakeScratch(m, s);
  PlantOutputs out;
  int checked = 0;
  for (int k = 0; k < 15000; ++k) {
    const double y = s.p_0G.y();
    ASSERT_GT(y, -10.0);  // stays inside the first two segments
    ASSERT_EQ(StepPlant(m, {}, s, w, &out), StepStatus::kOk);
    if (k % 1000 != 0) continue;
    // The row values bracketing y, interpolated by hand.
    const Vec4& a = y < -2.0 ? kRows[0] : kRows[1];
    const Vec4& b = y < -2.0 ? kRows[1] : kRows[2];
    const double f = (y - a[0]) / (b[0] - a[0]);
    const Vec3 expected = (1.0 - f) * a.tail<3>() + f * b.tail<3>();
    EXPECT_LT((out.current_0 - expected).norm(), 1e-14) << "y = " << y;
    ++checked;
  }
  EXPECT_EQ(checked, 15);
  EXPECT_LT(s.p_0G.y(), -2.5);  // it did cross the row at y = -2
}

std::vector<Violation> BuildViolations(const std::vector<Vec4>& rows) {
  PlantConfig c;
  c.environment.current_profile = rows;
  try {
    (void)c.Build();
  } catch (const ConfigError& e) {
    return e.violations();
  }
  return {};
}

TEST(CurrentProfile, RowsThatDoNotStrictlyIncreaseInHeightAreRefused) {
  const auto equal = BuildViolations({Vec4(0.0, 0.1, 0.0, 0.0), Vec4(0.0, 0.2, 0.0, 0.0)});
  ASSERT_EQ(equal.size(), 1u);
  EXPECT_EQ(equal[0].key, "environment.current_profile[1][0]");
  EXPECT_NE(equal[0].allowed.find("strictly increasing"), std::string::npos) << equal[0].allowed;

  const auto down = BuildViolations({Vec4(-1.0, 0, 0, 0), Vec4(3.0, 0, 0, 0), Vec4(2.0, 0, 0, 0), Vec4(4.0, 0, 0, 0)});
  ASSERT_EQ(down.size(), 1u);
  EXPECT_EQ(down[0].key, "environment.current_profile[2][0]");
  EXPECT_EQ(down[0].value, "2");

  EXPECT_TRUE(BuildViolations({Vec4(-1.0, 0, 0, 0), Vec4(-0.999, 0, 0, 0)}).empty());
  EXPECT_TRUE(BuildViolations({}).empty());
}

TEST(CurrentProfile, NonFiniteOrExcessiveValuesAreRefusedOnceEach) {
  const auto nan = BuildViolations({Vec4(0.0, 0.1, 0.0, 0.0), Vec4(std::nan(""), 0.2, 0.0, 0.0)});
  ASSERT_EQ(nan.size(), 1u);
  EXPECT_EQ(nan[0].key, "environment.current_profile[1][0]");
  const auto fast = BuildViolations({Vec4(0.0, 0.1, 0.0, 10.5)});
  ASSERT_EQ(fast.size(), 1u);
  EXPECT_EQ(fast[0].key, "environment.current_profile[0][3]");
  EXPECT_NE(fast[0].allowed.find("[-10, 10] m/s"), std::string::npos);
}

}  // namespace
}  // namespace swan
