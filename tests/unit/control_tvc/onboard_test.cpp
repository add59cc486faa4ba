// The embedding API (swan/control/onboard.hpp) used as a caller with its own plant would: this
// executable links swan::control (with swan::nav and swan::wrist) and no plant or simulator. The
// caller's "plant" here is a stand-in: drives that follow their references exactly and a vehicle
// held at a known pose, which is enough to check what the vehicle side does with its inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "swan/common/angles.hpp"
#include "swan/control/control_params.hpp"
#include "swan/control/onboard.hpp"

namespace swan {
namespace {

constexpr double kServoDt = 1e-3;
constexpr int kServoPerVehicle = 10;

SensorData LaunchSensors(const WristModel& wrist) {
  SensorData s;
  s.theta = wrist.theta_home();
  s.heading = 0.0;
  s.sigma_p = Vec3::Constant(5.0);
  s.sigma_v = Vec3::Constant(0.1);
  s.sigma_attitude = Vec3(DegToRad(5.0), DegToRad(1.0), DegToRad(1.0));
  s.sigma_current = Vec3::Constant(0.1);
  return s;
}

TEST(Onboard, SwansDockingControllerRunsOnTheCallersSensorsAndTurnsTowardsItsReference) {
  const WristModel wrist = WristModel::Build(WristParams{});
  const ControlParams cp{};
  const MissionParams mission{};  // the paper's docking at (50, 20, -50), 45° to the left
  const std::unique_ptr<Controller> law = MakeMissionController(wrist, cp, mission);
  OnboardController ob(*law, nullptr, ThrustGain(cp.vehicle_model));
  EXPECT_FALSE(ob.has_filter());
  SensorData drives = LaunchSensors(wrist);
  ob.Start(drives);
  // The caller's navigation: the vehicle at the origin, level, at 1 m/s forward (at rest the
  // pitch reference is held at 0: no depth change without forward speed, docs/math.md §7).
  NavigationState nav = drives;
  nav.v_b = Vec3(1.0, 0.0, 0.0);
  nav.v_water_b = nav.v_b;
  ActuatorCommand cmd;
  for (int tick = 0; tick < 300; ++tick) {
    for (int j = 0; j < kServoPerVehicle; ++j) {
      drives.t += kServoDt;
      drives.theta = ob.law().telemetry().theta_ref;  // drives that follow exactly
      drives.prop_speed = cmd.prop_speed;
      ob.SetDriveSensors(drives);
      ob.SetNavigation(nav);
      if (j == 0) ob.TickVehicle(NavSamples{});
      ob.TickServo(cmd);
      ASSERT_TRUE(cmd.motor_voltage.allFinite());
    }
  }
  const ControlTelemetry& c = ob.law().telemetry();
  EXPECT_EQ(ob.law().mission_state(), MissionState::kRunning);
  EXPECT_GT(cmd.prop_speed, 0.0);  // it wants to move forward
  // The heading reference points left of the current heading (the target bears 45° left), and the
  // attitude loop turns the thrust the way that yaws the nose left: δr* > 0 (docs/math.md §1.4).
  EXPECT_GT(c.heading_ref, DegToRad(5.0));
  EXPECT_GT(c.delta_r_ref, 0.0);
  // The target is 20 m above: the pitch reference is nose up and δd* pitches the nose up (< 0).
  EXPECT_GT(c.pitch_ref, 0.0);
  EXPECT_LT(c.delta_d_ref, 0.0);
  // What the law saw is what the caller gave.
  EXPECT_EQ(ob.seen().theta, drives.theta);
  EXPECT_EQ(ob.seen().p_0G, nav.p_0G);
}

TEST(Onboard, WithTheFilterTheEstimateComesFromTheCallersSamplesAlone) {
  const WristModel wrist = WristModel::Build(WristParams{});
  const ControlParams cp{};
  MissionParams mission{};
  const std::unique_ptr<Controller> law = MakeMissionController(wrist, cp, mission);
  OnboardController ob(*law, std::make_unique<NavigationFilter>(NavParams{}, NavSensorSpec{}, NavVehicleModel{}),
                       ThrustGain(cp.vehicle_model));
  EXPECT_TRUE(ob.has_filter());
  SensorData first = LaunchSensors(wrist);  // the launch guess: the origin, heading 0
  ob.Start(first);
  // The vehicle is really at rest at p_true with heading 0.3 rad: the AHRS says so at 100 Hz,
  // the DVL (5 Hz) reads zero velocity, the depth cell (10 Hz) reads −y, fixes (1 Hz) give p_true.
  const Vec3 p_true(3.0, -2.0, 4.0);
  const double heading_true = 0.3;
  SensorData drives = first;
  for (int tick = 1; tick <= 3000; ++tick) {
    const double t = 0.01 * tick;
    NavSamples s;
    s.t = t;
    s.ahrs = {true, t, heading_true, 0.0, 0.0, Vec3::Zero()};
    if (tick % 20 == 0) s.dvl = {true, t, Vec3::Zero()};
    if (tick % 10 == 0) s.depth = {true, t, -p_true.y()};
    if (tick % 100 == 0) s.fix = {true, t, p_true};
    drives.t = t;
    ob.SetDriveSensors(drives);
    ob.SetNavigation(first);  // ignored with a filter
    ob.TickVehicle(s);
  }
  const NavigationState& est = ob.seen();
  EXPECT_LT((est.p_0G - p_true).norm(), 0.1);
  EXPECT_NEAR(est.heading, heading_true, DegToRad(0.5));
  EXPECT_LT(est.v_b.norm(), 0.02);
  EXPECT_EQ(est.health & kNavNotInitialised, 0u);
}

}  // namespace
}  // namespace swan
