// The small-angle series of common/angles.hpp against libm over their whole range.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "swan/common/angles.hpp"

namespace swan {
namespace {

TEST(SmallAngle, SeriesMatchLibmToOneRoundingOverTheirRange) {
  const double eps = std::numeric_limits<double>::epsilon();
  double worst_s = 0.0, worst_c = 0.0, worst_a = 0.0;
  const int n = 200001;
  for (int k = 0; k < n; ++k) {
    const double d = kSmallAngle * (2.0 * k / (n - 1) - 1.0);  // [−1/16, 1/16]
    double s, c;
    SinCosSmall(d, s, c);
    worst_s = std::max(worst_s, std::abs(s - std::sin(d)));
    worst_c = std::max(worst_c, std::abs(c - std::cos(d)));
    worst_a = std::max(worst_a, std::abs(AtanSmall(d) - std::atan(d)));
  }
  // Absolute errors within two roundings of the result's size (|sin|, |atan| ≤ 1/16, cos ≈ 1).
  EXPECT_LT(worst_s, 2.0 * eps * kSmallAngle);
  EXPECT_LT(worst_a, 2.0 * eps * kSmallAngle);
  EXPECT_LT(worst_c, 2.0 * eps);
}

}  // namespace
}  // namespace swan
