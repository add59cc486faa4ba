// Attitude blocks (paper W(s) with filtered derivative) and the sign logic of math.md §8.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "swan/common/rotation.hpp"
#include "swan/control/attitude.hpp"

namespace swan {
namespace {

AttitudeBlockParams Unsaturated() {
  AttitudeBlockParams p;
  p.t1 = 0.5;
  p.t2 = 0.3;
  p.k_y = 2.0;
  p.t_f = 0.04;
  p.output_max = 1e9;
  return p;
}

TEST(AttitudeBlock, StepResponseEqualsTheAnalyticStepOfTheFilteredPid) {
  // u(t) = K_y E (T1/T_f e^{−t/T_f} + T2 + t) for a step E applied at t = 0.
  const AttitudeBlockParams p = Unsaturated();
  AttitudeBlock b(p);
  const double dt = 0.01, e = 0.3;
  static_cast<void>(b.Update(0.0, dt, false));  // initialise at zero error
  for (int k = 1; k <= 300; ++k) {
    const double u = b.Update(e, dt, false);
    const double t = k * dt;
    const double expected = p.k_y * e * (p.t1 / p.t_f * std::exp(-t / p.t_f) + p.t2 + t);
    ASSERT_NEAR(u, expected, 1e-12 * (1.0 + std::abs(expected))) << "k = " << k;
  }
}

TEST(AttitudeBlock, PiecewiseConstantInputMatchesAFineRk4OfTheContinuousBlock) {
  const AttitudeBlockParams p = Unsaturated();
  AttitudeBlock b(p);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> err(-1.0, 1.0);
  const double dt = 0.01;
  double x = 0.0, integral = 0.0;  // independent states: x' = (e − x)/T_f, I' = e
  static_cast<void>(b.Update(0.0, dt, false));
  for (int k = 0; k < 500; ++k) {
    const double e = err(rng);
    const int sub = 200;
    const double h = dt / sub;
    for (int i = 0; i < sub; ++i) {
      auto f = [&](double xs) { return (e - xs) / p.t_f; };
      const double k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
      x += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      integral += h * e;
    }
    const double expected = p.k_y * (p.t1 * (e - x) / p.t_f + p.t2 * e + integral);
    ASSERT_NEAR(b.Update(e, dt, false), expected, 1e-9) << "k = " << k;
  }
}

TEST(AttitudeBlock, OutputIsClippedAndTheIntegratorStopsWhileSaturated) {
  AttitudeBlockParams p = Unsaturated();
  p.output_max = DegToRad(25.0);
  AttitudeBlock b(p);
  double integral_at_saturation = -1.0;
  for (int k = 0; k < 1000; ++k) {
    const double u = b.Update(0.5, 0.01, false);
    EXPECT_LE(std::abs(u), p.output_max + 1e-15);
    if (b.state().saturated && integral_at_saturation < 0.0) integral_at_saturation = b.state().integral;
  }
  ASSERT_GE(integral_at_saturation, 0.0);
  // With 0.5 rad of error the proportional term alone is 0.3 rad > 25 deg, so the block saturates
  // at once and the integrator must not wind up at all.
  EXPECT_NEAR(b.state().integral, integral_at_saturation, 1e-15);
  EXPECT_NEAR(b.Update(0.5, 0.01, false), p.output_max, 1e-15);
  // Reversing the error leaves saturation immediately (no wound-up integral to unwind).
  EXPECT_LT(b.Update(-0.5, 0.01, false), 0.0);
}

TEST(AttitudeBlock, FreezeHoldsTheIntegrator) {
  AttitudeBlock b(Unsaturated());
  for (int k = 0; k < 10; ++k) static_cast<void>(b.Update(0.1, 0.01, false));
  const double held = b.state().integral;
  for (int k = 0; k < 10; ++k) static_cast<void>(b.Update(0.1, 0.01, true));
  EXPECT_EQ(b.state().integral, held);
  static_cast<void>(b.Update(0.1, 0.01, false));
  EXPECT_NEAR(b.state().integral, held + 0.001, 1e-15);
}

TEST(AttitudeController, DeflectionSignsFollowMath8AndFlipWithReverseThrust) {
  AttitudeController fwd{AttitudeParams{}};
  AttitudeController rev{AttitudeParams{}};
  const Deflection a = fwd.Update(0.1, 0.05, 25.0, 0.01);
  const Deflection r = rev.Update(0.1, 0.05, -25.0, 0.01);
  // T > 0: turn left (e_φ > 0) needs δr > 0; nose up (e_ψ > 0) needs δd < 0 (math.md §1.4).
  EXPECT_GT(a.delta_r, 0.0);
  EXPECT_LT(a.delta_d, 0.0);
  EXPECT_DOUBLE_EQ(r.delta_r, -a.delta_r);
  EXPECT_DOUBLE_EQ(r.delta_d, -a.delta_d);
}

TEST(AttitudeController, WeakThrustFreezesIntegratorsAndZeroThrustKeepsTheLastSign) {
  AttitudeController c{AttitudeParams{}};
  static_cast<void>(c.Update(0.01, 0.01, -25.0, 0.01));
  const double held = c.heading_block().state().integral;
  const double held_pitch = c.pitch_block().state().integral;
  ASSERT_NE(held_pitch, 0.0);  // the first tick integrated the pitch error too
  const Deflection at_zero = c.Update(0.01, 0.01, 0.0, 0.01);
  EXPECT_EQ(c.thrust_sign(), -1);
  EXPECT_LT(at_zero.delta_r, 0.0);                          // still the reverse-thrust sign
  const Deflection weak = c.Update(0.01, 0.01, 0.5, 0.01);  // |T| < freeze_thrust
  EXPECT_EQ(c.heading_block().state().integral, held);
  EXPECT_EQ(c.pitch_block().state().integral, held_pitch);
  EXPECT_GT(weak.delta_r, 0.0);  // the sign of the actual (small) thrust
  static_cast<void>(c.Update(0.01, 0.01, 25.0, 0.01));
  EXPECT_GT(c.heading_block().state().integral, held);
}

// Linearised yaw/pitch about cruise (docs/guidance.md §2): (J + J_A) s² θ = |PG| T δ − k θ, with a
// first-order servo lag and the block sampled at 100 Hz. Returns the largest |error| in the last
// 10 s of a 60 s response to a 0.1 rad step.
double LateError(const AttitudeBlockParams& p, double restoring) {
  const double j = 14.8, b = 0.6 * 25.0, tau_servo = 0.03, dt = 0.01;
  AttitudeBlock blk(p);
  double th = 0.0, w = 0.0, delta = 0.0, late = 0.0;
  for (int k = 0; k < 6000; ++k) {
    const double u = blk.Update(0.1 - th, dt, false);
    for (int i = 0; i < 10; ++i) {  // plant at 1 kHz, explicit Euler on a smooth system
      const double h = dt / 10;
      delta += h * (u - delta) / tau_servo;
      const double acc = (b * delta - restoring * th) / j;
      w += h * acc;
      th += h * w;
    }
    if (k >= 5000) late = std::max(late, std::abs(0.1 - th));
    if (!std::isfinite(th) || std::abs(th) > 1e3) return 1e9;
  }
  return late;
}

TEST(AttitudeTuning, DefaultGainsSettleTheLinearisedLoopsAndThePaperGainsDoNot) {
  AttitudeBlockParams tuned;
  tuned.output_max = 10.0;  // small-signal analysis: keep it linear
  AttitudeBlockParams paper = AttitudeParams::Paper().heading;
  paper.output_max = 10.0;
  EXPECT_LT(LateError(tuned, 0.0), 1e-4);
  EXPECT_LT(LateError(tuned, 15.7), 1e-4);
  EXPECT_GT(LateError(paper, 0.0), 0.1);
  EXPECT_GT(LateError(paper, 15.7), 0.1);
}

TEST(AttitudeTuning, RouthHurwitzOfTheContinuousLoopsMatchesTheDocumentedNumbers) {
  // 14.8 s³ + b K_y T1 s² + (b K_y T2 + k) s + b K_y = 0 is stable iff a2 a1 > a3 a0.
  auto routh = [](const AttitudeBlockParams& p, double thrust, double k) {
    const double b = 0.6 * thrust;
    const double a3 = 14.8, a2 = b * p.k_y * p.t1, a1 = b * p.k_y * p.t2 + k, a0 = b * p.k_y;
    return (a2 * a1 - a3 * a0) / a2;  // first-column Routh entry of the s¹ row
  };
  const AttitudeBlockParams paper = AttitudeParams::Paper().heading;
  EXPECT_NEAR(routh(paper, 25.0, 0.0), -731.0, 1e-9);
  EXPECT_NEAR(routh(paper, 25.0, 15.7), -715.3, 1e-9);
  const AttitudeBlockParams tuned{};
  for (double thrust : {5.0, 10.0, 25.0, 50.0, 100.0}) {
    EXPECT_GT(routh(tuned, thrust, 0.0), 0.0) << thrust;
    EXPECT_GT(routh(tuned, thrust, 15.7), 0.0) << thrust;
  }
}

}  // namespace
}  // namespace swan

namespace swan {
namespace {

// The D term from rates (controller.attitude.derivative: rates) against the error form: for a
// noise-free angle and its exact rate they agree to the trapezoid's error; with noise on the
// angle only, the rate form does not differentiate it.
TEST(AttitudeRateDerivative, AgreesWithTheErrorFormForPerfectSensing) {
  AttitudeBlockParams p;  // default gains, T_f = 0.03 s
  AttitudeBlock by_error(p), by_rate(p);
  const double dt = 0.01, w = 0.7;
  double worst = 0.0, scale = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * dt;
    const double ref = 0.3 * std::sin(0.2 * t);         // set-point [rad]
    const double angle = 0.25 * std::sin(w * t + 0.4);  // measured angle [rad]
    const double rate = 0.25 * w * std::cos(w * t + 0.4);
    const double a = by_error.Update(ref - angle, dt, false);
    const double b = by_rate.UpdateWithRate(ref - angle, ref, rate, dt, false);
    worst = std::max(worst, std::abs(a - b));
    scale = std::max(scale, std::abs(a));
  }
  std::printf("[ measured ] rate vs error D form: worst output difference %.3g of %.3g\n", worst, scale);
  EXPECT_LT(worst, 1e-3 * scale);
}

TEST(AttitudeRateDerivative, NoiseOnTheAngleIsNotDifferentiated) {
  AttitudeBlockParams p;
  p.t2 = 0.0;  // D and I only: the output spread is the D term's
  p.k_y = 1.0;
  p.output_max = 10.0;
  AttitudeBlock by_error(p), by_rate(p);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 0.01);  // 0.57 deg of angle noise
  double se = 0.0, sr = 0.0;
  const int steps = 5000;
  for (int k = 0; k < steps; ++k) {
    const double noisy = n(rng);  // true angle 0, set-point 0, true rate 0
    se += std::pow(by_error.Update(-noisy, 0.01, true), 2);
    sr += std::pow(by_rate.UpdateWithRate(-noisy, 0.0, 0.0, 0.01, true), 2);
  }
  std::printf("[ measured ] D-term rms from 0.01 rad angle noise: error form %.4f, rate form %.4f\n",
              std::sqrt(se / steps), std::sqrt(sr / steps));
  EXPECT_GT(std::sqrt(se / steps), 0.1);    // T1 = 4.2 s² times a differentiated 0.01 rad noise
  EXPECT_LT(std::sqrt(sr / steps), 1e-12);  // nothing reaches the rate form's D term
}

TEST(AttitudeRateDerivative, HeadingAndPitchRatesInvertTheEulerKinematics) {
  // ω_b of R = Ry(φ)Rz(ψ)Rx(ϑ) for given angle rates, by finite differences of the rotation.
  const double phi = 0.3, psi = -0.4, th = 0.7, dphi = 0.11, dpsi = -0.05, dth = 0.2, h = 1e-6;
  const Mat3 R0 = RotationFromEuler({phi, psi, th});
  const Mat3 R1 = RotationFromEuler({phi + dphi * h, psi + dpsi * h, th + dth * h});
  const Mat3 W = R0.transpose() * (R1 - R0) / h;  // [ω_b]×
  const Vec3 w_b(W(2, 1), W(0, 2), W(1, 0));
  const AttitudeRates r = HeadingPitchRates(w_b, psi, th);
  EXPECT_NEAR(r.heading_rate, dphi, 1e-6);
  EXPECT_NEAR(r.pitch_rate, dpsi, 1e-6);
}

}  // namespace
}  // namespace swan
