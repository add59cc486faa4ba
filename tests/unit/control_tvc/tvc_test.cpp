// ThrustVectorControl and OpenLoopController against an ideal wrist (θ = θ* every tick): the
// composition of torque balance, allocation and servos, and the open-loop schedules.
#include <gtest/gtest.h>

#include <cmath>

#include "swan/common/rotation.hpp"
#include "swan/control/open_loop.hpp"
#include "swan/control/thrust_vector_control.hpp"

namespace swan {
namespace {

double AngleBetween(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

Vec3 RequestAxisS(const Deflection& d) {
  const Vec3 t_b = ThrustAxisBody(d);
  return Vec3(t_b.y(), t_b.z(), t_b.x());
}

SensorData HomeSensors(const WristModel& m) {
  SensorData s;
  s.theta = m.theta_home();
  return s;
}

TEST(ThrustVectorControl, DuctTurnsAtTheFeedforwardRateAndTheAxisStaysOnTheRequest) {
  const WristModel m = WristModel::Build(WristParams{});
  TvcParams p;
  ThrustVectorControl tvc(m, p);
  SensorData s = HomeSensors(m);
  s.prop_speed = 10.0;
  tvc.Start(s);
  const Deflection d{DegToRad(12.0), DegToRad(-8.0)};
  tvc.SetDemand(d, 10.0);
  ActuatorCommand cmd;
  const double dt_servo = 1e-3;
  double worst = 0.0;
  for (int k = 0; k < 5000; ++k) {
    s.t = (k + 1) * dt_servo;
    if (k % 10 == 0) tvc.UpdateVehicle(s, 0.01);
    tvc.TickServo(s, dt_servo, cmd);
    s.theta = tvc.allocation().theta_ref;  // ideal servo
    if (k > 1000) {
      const FkResult fk = SolveFk(m, s.theta);
      worst = std::max(worst, AngleBetween(fk.R_sp * Vec3::UnitZ(), RequestAxisS(d)));
    }
  }
  EXPECT_NEAR(tvc.duct_angle(), -CalcDuctSpeedRatio(p.model) * 10.0 * 5.0, 1e-9);
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(cmd.prop_speed, 10.0);
  ControlTelemetry tel;
  tvc.FillTelemetry(tel);
  EXPECT_DOUBLE_EQ(tel.delta_d_ref, d.delta_d);
  EXPECT_DOUBLE_EQ(tel.duct_angle_ref, tvc.duct_angle());
  EXPECT_DOUBLE_EQ(tel.duct_rate_ref, -CalcDuctSpeedRatio(p.model) * 10.0);
  EXPECT_EQ(tel.theta_ref, tvc.allocation().theta_ref);
}

TEST(ThrustVectorControl, StartRecoversTheDuctPhaseFromTheEncodersSoNothingJumps) {
  const WristModel m = WristModel::Build(WristParams{});
  const Deflection d{DegToRad(10.0), DegToRad(5.0)};
  const double sigma0 = 7.3, roll = 0.2;  // multi-turn duct phase, rolled hull
  SensorData s;
  s.roll = roll;
  s.theta = SolveThrustIk(m, d, sigma0, roll).theta;
  ThrustVectorControl tvc(m, TvcParams{});
  tvc.Start(s);
  EXPECT_NEAR(tvc.duct_angle(), sigma0, 1e-9);
  tvc.SetDemand(d, 0.0);
  ActuatorCommand cmd;
  tvc.TickServo(s, 1e-3, cmd);
  EXPECT_LT((tvc.allocation().theta_ref - s.theta).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(cmd.motor_voltage.cwiseAbs().maxCoeff(), 1e-6);
}

TEST(OpenLoop, ThrustScheduleUsesTheInversePropellerLaw) {
  const ControllerModelParams m;
  OpenLoopParams p;
  p.prop_mode = PropScheduleMode::kThrust;
  p.thrust0 = 25.0;
  p.thrust1 = -40.0;
  p.t_step = 2.0;
  // math.md §4.1: n = 10.1 rev/s at 25 N, T = ρD⁴K_T n|n| both ways.
  EXPECT_NEAR(ScheduledPropSpeed(p, m, 1.0), 10.08, 0.01);
  const double n1 = ScheduledPropSpeed(p, m, 2.0);
  EXPECT_LT(n1, 0.0);
  EXPECT_NEAR(1025.0 * std::pow(0.2, 4) * 0.15 * n1 * std::abs(n1), -40.0, 1e-9);
}

TEST(OpenLoop, SineScheduleStaysInItsPlaneWithTheRequestedAmplitude) {
  OpenLoopParams p;
  p.deflection_mode = DeflectionScheduleMode::kSine;
  p.sine_amplitude = DegToRad(10.0);
  p.sine_frequency = 0.5;
  p.sine_azimuth = DegToRad(90.0);  // horizontal plane: δr only
  double max_dr = 0.0;
  for (int k = 0; k < 400; ++k) {
    const double t = k * 0.01;
    const Deflection d = ScheduledDeflection(p, t);
    EXPECT_NEAR(d.delta_d, 0.0, 1e-12);
    EXPECT_NEAR(d.delta_r, DegToRad(10.0) * std::sin(kPi * t), 1e-12);
    max_dr = std::max(max_dr, std::abs(d.delta_r));
  }
  EXPECT_NEAR(max_dr, DegToRad(10.0), 1e-9);
}

TEST(OpenLoop, FixedDuctRateOverridesTheTorqueBalance) {
  const WristModel m = WristModel::Build(WristParams{});
  OpenLoopParams p;
  p.duct_mode = DuctScheduleMode::kFixedRate;
  p.duct_rate = 1.5;
  OpenLoopController c(m, TvcParams{}, p);
  SensorData s = HomeSensors(m);
  s.prop_speed = 10.0;
  c.Start(s);
  ActuatorCommand cmd;
  for (int k = 1; k <= 1000; ++k) {
    s.t = k * 1e-3;
    if (k % 10 == 1) c.TickVehicle(s);
    c.TickServo(s, cmd);
    s.theta = c.tvc().allocation().theta_ref;
  }
  EXPECT_NEAR(c.telemetry().duct_angle_ref, 1.5 * 1.0, 1e-9);  // 1000 servo ticks of 1 ms
  EXPECT_DOUBLE_EQ(c.telemetry().duct_rate_ref, 1.5);
  EXPECT_EQ(cmd.prop_speed, 10.0);
}

}  // namespace
}  // namespace swan
