// Torque balance and roll loop (math.md §4.2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "swan/control/torque_balance.hpp"

namespace swan {
namespace {

TEST(TorqueBalance, SpeedRatioMatchesTheDesignNoteValue) {
  // math.md §4.2 quotes k_σ = 0.314 and σ̇ = −6.3 rad/s at full thrust (n = 20.2 rev/s).
  const ControllerModelParams m;
  EXPECT_NEAR(CalcDuctSpeedRatio(m), 0.314, 5e-4);
  TorqueBalanceParams p;
  p.mode = TorqueBalanceMode::kFeedforward;
  TorqueBalance tb(p, m);
  EXPECT_NEAR(tb.Update(20.2, 0.0, 0.0, 0.0, 0.01).rate, -6.3, 0.05);
}

TEST(TorqueBalance, FeedforwardCancelsThePropellerTorqueExactly) {
  ControllerModelParams m;
  m.k_q = 0.021;  // any estimates: the identity must hold for the model used
  m.duct_drag = 0.037;
  TorqueBalanceParams p;
  p.mode = TorqueBalanceMode::kFeedforward;
  p.duct_rate_max = 1e9;
  TorqueBalance tb(p, m);
  for (double n : {-23.0, -7.5, -0.3, 0.0, 0.4, 5.0, 12.5, 31.0}) {
    const double rate = tb.Update(n, 0.0, 0.0, 0.0, 0.01).rate;
    const double q_t = m.water_density * std::pow(m.prop_diameter, 5) * m.k_q * n * std::abs(n);
    // ρD⁵K_Q n|n| + K_d σ̇|σ̇| = 0 and the duct counter-rotates.
    EXPECT_NEAR(q_t + m.duct_drag * rate * std::abs(rate), 0.0, 1e-12 * (1.0 + std::abs(q_t))) << n;
    if (n != 0.0) {
      EXPECT_LT(rate * n, 0.0);
    }
  }
}

TEST(TorqueBalance, RollLoopWithZeroRollEqualsTheFeedforwardAtAnyTilt) {
  const ControllerModelParams m;
  TorqueBalanceParams p;
  TorqueBalance tb(p, m);
  for (double tilt : {0.0, 0.2, 0.6}) {
    const TorqueBalanceOutput& o = tb.Update(12.0, 0.0, 0.0, tilt, 0.01);
    EXPECT_NEAR(o.rate, -CalcDuctSpeedRatio(m) * 12.0, 1e-12);
    EXPECT_NEAR(o.rate_roll, 0.0, 1e-12);
  }
}

TEST(TorqueBalance, LeftHandedScrewReversesTheDuct) {
  ControllerModelParams m;
  m.spin_direction = -1;
  TorqueBalanceParams p;
  p.mode = TorqueBalanceMode::kFeedforward;
  TorqueBalance tb(p, m);
  EXPECT_NEAR(tb.Update(10.0, 0.0, 0.0, 0.0, 0.01).rate, +CalcDuctSpeedRatio(m) * 10.0, 1e-12);
}

TEST(TorqueBalance, OffModeHoldsTheDuct) {
  TorqueBalanceParams p;
  p.mode = TorqueBalanceMode::kOff;
  TorqueBalance tb(p, ControllerModelParams{});
  EXPECT_EQ(tb.Update(15.0, 0.3, 0.1, 0.2, 0.01).rate, 0.0);
}

TEST(TorqueBalance, DuctRateIsClampedAndTheRollIntegralDoesNotWindUp) {
  TorqueBalanceParams p;
  p.duct_rate_max = 2.0;
  TorqueBalance tb(p, ControllerModelParams{});
  // A positive roll demands a larger positive S, which is already beyond the limit.
  for (int k = 0; k < 1000; ++k) {
    const TorqueBalanceOutput& o = tb.Update(-15.0, 0.2, 0.0, 0.0, 0.01);
    ASSERT_TRUE(o.clamped);
    ASSERT_DOUBLE_EQ(o.rate, 2.0);
  }
  EXPECT_EQ(tb.roll_integral(), 0.0);
}

// Toy roll model: J ṗ = −cos ε (Q_T + K_d σ̇|σ̇|) − W Y_c sin ϑ − c p, with the TRUE K_Q differing
// from the controller's estimate and the duct following σ̇* instantly.
struct RollRun {
  double final_roll{0.0};
  double iae{0.0};  ///< ∫|ϑ| dt [rad·s]
};

RollRun RunToyRoll(TorqueBalanceMode mode, double k_q_true, double roll0, double seconds) {
  const ControllerModelParams m;  // controller's estimates
  TorqueBalanceParams p;
  p.mode = mode;
  TorqueBalance tb(p, m);
  const double J = 2.0, WYc = 80.0 * 9.81 * 0.02, c = 0.5, tilt = 0.3, n = 15.0, dt = 0.01;
  const double q_t = m.water_density * std::pow(m.prop_diameter, 5) * k_q_true * n * n;
  double roll = roll0, p_rate = 0.0;
  RollRun r;
  const int steps = static_cast<int>(seconds / dt);
  for (int k = 0; k < steps; ++k) {
    const double rate = tb.Update(n, roll, p_rate, tilt, dt).rate;
    const double m_x =
        -std::cos(tilt) * (q_t + m.duct_drag * rate * std::abs(rate)) - WYc * std::sin(roll) - c * p_rate;
    p_rate += dt * m_x / J;
    roll += dt * p_rate;
    r.iae += std::abs(roll) * dt;
  }
  r.final_roll = roll;
  return r;
}

TEST(TorqueBalance, FeedforwardAloneLeavesTheClosedFormRollOffsetUnderModelError) {
  const double k_q_true = 1.5 * 0.015;
  const RollRun ff = RunToyRoll(TorqueBalanceMode::kFeedforward, k_q_true, 0.0, 120.0);
  // Equilibrium: W Y_c sin ϑ = −cos ε (Q_T,true − Q̂_T).
  const double dq = 1025.0 * std::pow(0.2, 5) * (k_q_true - 0.015) * 15.0 * 15.0;
  const double expected = std::asin(-std::cos(0.3) * dq / (80.0 * 9.81 * 0.02));
  EXPECT_NEAR(ff.final_roll, expected, 1e-3 * std::abs(expected));
  EXPECT_GT(std::abs(expected), DegToRad(1.0));
}

TEST(TorqueBalance, RollFeedbackDrivesTheRollOffsetBack) {
  const double k_q_true = 1.5 * 0.015;
  const RollRun ff = RunToyRoll(TorqueBalanceMode::kFeedforward, k_q_true, 0.0, 120.0);
  const RollRun fb = RunToyRoll(TorqueBalanceMode::kFeedforwardAndRoll, k_q_true, 0.0, 120.0);
  EXPECT_LT(std::abs(fb.final_roll), 0.01 * std::abs(ff.final_roll));
  // And an initial roll of 10° (no model error) is brought back: with the right sign it decays.
  // A 10° initial roll with an exact model: only the hull's own W Y_c and light damping bring it
  // back under feed-forward; the roll loop adds stiffness and damping.
  const RollRun ff10 = RunToyRoll(TorqueBalanceMode::kFeedforward, 0.015, DegToRad(10.0), 20.0);
  const RollRun fb10 = RunToyRoll(TorqueBalanceMode::kFeedforwardAndRoll, 0.015, DegToRad(10.0), 20.0);
  std::printf(
      "roll 10 deg initial, IAE over 20 s: feed-forward %.4f rad*s, with feedback %.4f rad*s; "
      "final %.2e / %.2e rad\n",
      ff10.iae, fb10.iae, ff10.final_roll, fb10.final_roll);
  EXPECT_LT(fb10.iae, 0.25 * ff10.iae);
  EXPECT_LT(std::abs(fb10.final_roll), DegToRad(0.01));
}

TEST(TorqueBalance, ReversedRollFeedbackSignWouldDestabilise) {
  // Cross-check of the sign: the same loop with negated gains makes the 10° offset grow.
  const ControllerModelParams m;
  TorqueBalanceParams p;
  p.k_roll = -p.k_roll - 20.0;  // negative stiffness beyond the hydrostatic W Y_c
  p.k_roll_rate = -p.k_roll_rate;
  p.k_roll_int = 0.0;
  p.duct_rate_max = 1e3;
  TorqueBalance tb(p, m);
  const double J = 2.0, WYc = 80.0 * 9.81 * 0.02, n = 15.0, dt = 0.01;
  const double q_t = CalcPropTorqueEstimate(m, n);
  double roll = DegToRad(1.0), p_rate = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double rate = tb.Update(n, roll, p_rate, 0.0, dt).rate;
    const double m_x = -(q_t + m.duct_drag * rate * std::abs(rate)) - WYc * std::sin(roll);
    p_rate += dt * m_x / J;
    roll += dt * p_rate;
  }
  EXPECT_GT(std::abs(roll), DegToRad(5.0));
}

}  // namespace
}  // namespace swan
