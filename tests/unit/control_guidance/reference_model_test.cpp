// The set-point reference model (control/reference_model.hpp, docs/guidance.md §2.5) against the
// closed-form step responses of the second-order system it discretises, its wrapping of headings
// and its hand-over from the measured attitude.
#include "swan/control/reference_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "swan/common/angles.hpp"

namespace swan {
namespace {

AttitudeReferenceParams Params(double omega_n, double zeta) {
  AttitudeReferenceParams p;
  p.omega_n = omega_n;
  p.zeta = zeta;
  return p;
}

// The model starts at rest at 0 (Follow) and the set-point steps to r. The step is held over
// every interval, so the exact discretisation reproduces the continuous response at the samples;
// the input of step k acts over the interval ending at t = k dt.
TEST(ReferenceModel, CriticallyDampedStepIsTheClosedForm) {
  const double w = 2.0, dt = 0.01, r = 0.3;
  ReferenceModel m(Params(w, 1.0), false);
  m.Follow(0.0, 0.0);
  double worst = 0.0;
  for (int k = 1; k <= 500; ++k) {
    const double t = k * dt;
    const double y = m.Step(r, dt);
    worst = std::max(worst, std::abs(y - r * (1.0 - (1.0 + w * t) * std::exp(-w * t))));
    EXPECT_NEAR(m.rate(), r * w * w * t * std::exp(-w * t), 1e-9);
  }
  EXPECT_LT(worst, 1e-10);
}

TEST(ReferenceModel, UnderdampedStepIsTheClosedForm) {
  const double w = 3.0, z = 0.4, dt = 0.01, r = -0.2;
  const double wd = w * std::sqrt(1.0 - z * z), phi = std::acos(z);
  ReferenceModel m(Params(w, z), false);
  m.Follow(0.0, 0.0);
  for (int k = 1; k <= 400; ++k) {
    const double t = k * dt;
    const double exact = r * (1.0 - std::exp(-z * w * t) * std::sin(wd * t + phi) / std::sqrt(1.0 - z * z));
    EXPECT_NEAR(m.Step(r, dt), exact, 1e-10) << "t = " << t;
  }
}

// A heading set-point across ±180° is reached the short way, and the output stays wrapped.
TEST(ReferenceModel, HeadingTakesTheShortWayAcrossPi) {
  ReferenceModel m(Params(2.0, 1.0), true);
  m.Follow(DegToRad(175.0), 0.0);
  double y = 0.0;
  for (int k = 0; k < 1000; ++k) {
    y = m.Step(DegToRad(-175.0), 0.01);
    EXPECT_LE(std::abs(y), kPi);
    // never passes through the long way (|heading| below 170°)
    EXPECT_GT(std::abs(y), DegToRad(170.0) - 1e-9);
  }
  EXPECT_NEAR(WrapPi(y - DegToRad(-175.0)), 0.0, 1e-6);
  // The same without the wrap: a set-point of −175° from 175° goes the long way round.
  ReferenceModel lin(Params(2.0, 1.0), false);
  lin.Follow(DegToRad(175.0), 0.0);
  for (int k = 0; k < 200; ++k) y = lin.Step(DegToRad(-175.0), 0.01);
  EXPECT_LT(y, DegToRad(100.0));
}

// Follow hands over from the measured attitude: the model continues from that angle and rate (a
// start at rate ω continues along it, with the model's acceleration, for a small step), and the first Step without
// Follow starts at the set-point itself.
TEST(ReferenceModel, FollowAndFirstStep) {
  ReferenceModel m(Params(1.0, 1.0), false);
  EXPECT_FALSE(m.initialised());
  EXPECT_DOUBLE_EQ(m.Step(0.5, 0.01), 0.5);  // no history: starts at the set-point, at rest
  m.Follow(0.1, 0.2);
  EXPECT_TRUE(m.initialised());
  // x(h) = x0 + v h + a h²/2 + O(h³) with a = ω²(r − x0) − 2ζω v = −0.4 rad/s².
  EXPECT_NEAR(m.Step(0.1, 1e-4), 0.1 + 0.2 * 1e-4 - 0.2 * 1e-8, 1e-12);
  m.Reset();
  EXPECT_FALSE(m.initialised());
  EXPECT_FALSE(ReferenceModel(AttitudeReferenceParams{}, true).enabled());  // ω_n = 0: off
}

}  // namespace
}  // namespace swan
