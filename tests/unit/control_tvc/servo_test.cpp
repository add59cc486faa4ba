// Servo PID and feed-forward, unit level (math.md §5). Closed-loop tests against the plant's
// drive are in servo_closed_loop_test.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "swan/control/servo.hpp"

namespace swan {
namespace {

TEST(Servo, FirstStepIsPurelyProportionalWithoutDerivativeKick) {
  ServoParams p;
  p.friction_compensation = false;
  p.back_emf_feedforward = false;
  ServoState st;
  const ServoOutput o = StepServo(p, ControllerModelParams{}, 0.01, 0.0, 0.0, 1e-3, st);
  EXPECT_DOUBLE_EQ(o.voltage, 400.0 * 0.01);
}

TEST(Servo, DerivativeOfARampingErrorConvergesToKyTdSlope) {
  ServoParams p;
  p.friction_compensation = false;
  p.back_emf_feedforward = false;
  ServoState st;
  const double dt = 1e-3, slope = 0.05;  // error grows 0.05 rad/s
  ServoOutput o;
  double e = 0.0;
  for (int k = 0; k < 200; ++k) {
    e = slope * k * dt;
    o = StepServo(p, ControllerModelParams{}, e, 0.0, 0.0, dt, st);
  }
  EXPECT_NEAR(o.voltage, p.k_y * (e + p.t_d * slope), 1e-9);
}

TEST(Servo, FeedforwardIsZeroAtStandstillAndMatchesTheMotorEquationAboveTheBand) {
  const ServoParams p;
  const ControllerModelParams m;
  EXPECT_EQ(CalcServoFeedforward(p, m, 0.0), 0.0);
  const double rate = 0.3;  // joint rad/s → 30 rad/s at the motor, above ω_ε
  const double w = 100.0 * rate;
  // Steady state of R i = u − K_ω ω, K_m i = M_r + b ω.
  const double u = 0.4 / 0.02 * (0.01 + 1e-4 * w) + 0.02 * w;
  EXPECT_NEAR(CalcServoFeedforward(p, m, rate), u, 1e-12);
  EXPECT_NEAR(CalcServoFeedforward(p, m, -rate), -u, 1e-12);
  // Inside the band the dry part ramps linearly.
  const double small = 0.001;  // 0.1 rad/s at the motor: 1/5 of ω_ε
  EXPECT_NEAR(CalcServoFeedforward(p, m, small), 0.4 / 0.02 * (0.01 * 0.2 + 1e-4 * 0.1) + 0.02 * 0.1, 1e-12);
  ServoParams off = p;
  off.friction_compensation = false;
  off.back_emf_feedforward = false;
  EXPECT_EQ(CalcServoFeedforward(off, m, rate), 0.0);
}

TEST(Servo, VoltageIsSaturatedAndTheIntegralDoesNotWindUp) {
  ServoParams p;
  p.t_i = 0.05;
  p.friction_compensation = false;
  p.back_emf_feedforward = false;
  ServoState st;
  const ControllerModelParams m;
  for (int k = 0; k < 2000; ++k) {
    const ServoOutput o = StepServo(p, m, 1.0, 0.0, 0.0, 1e-3, st);  // 1 rad error: 400 V demand
    ASSERT_DOUBLE_EQ(o.voltage, 24.0);
    ASSERT_TRUE(o.saturated);
  }
  EXPECT_EQ(st.integral, 0.0);
  // When the error changes sign the output leaves saturation at once (no stored windup).
  ServoOutput o{};
  for (int k = 0; k < 50; ++k) o = StepServo(p, m, -0.001, 0.0, 0.0, 1e-3, st);
  EXPECT_LT(o.voltage, 0.0);
  EXPECT_GT(o.voltage, -24.0);
}

TEST(Servo, IntegralRemovesAConstantOffsetDemand) {
  // A plant needing a constant 3 V to hold still: u = 3 V ⇔ steady state. With the integral the
  // steady error goes to zero; without it it stays at 3/k_y.
  ServoParams p;
  p.t_i = 0.05;
  p.friction_compensation = false;
  p.back_emf_feedforward = false;
  const ControllerModelParams m;
  for (bool with_integral : {false, true}) {
    ServoParams q = p;
    if (!with_integral) q.t_i = 0.0;
    ServoState st;
    double theta = 0.0;
    for (int k = 0; k < 20000; ++k) {  // toy first-order plant θ̇ = 0.5 (u − 3)
      const ServoOutput o = StepServo(q, m, 0.1, 0.0, theta, 1e-4, st);
      theta += 1e-4 * 0.5 * (o.voltage - 3.0);
    }
    if (with_integral) {
      EXPECT_NEAR(theta, 0.1, 1e-6);
    } else {
      EXPECT_NEAR(theta, 0.1 - 3.0 / 400.0, 1e-6);
    }
  }
}

}  // namespace
}  // namespace swan
