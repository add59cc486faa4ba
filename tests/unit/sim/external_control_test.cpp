// The caller's controller in the loop (swan/sim/step.hpp ControlLevel, swan/control/external_control.hpp):
// a vehicle-level command equal to an open-loop schedule gives that open-loop run bitwise; a
// caller's Controller that forwards to SWAN's gives the scenario's run bitwise; drive-level
// voltages move the drives as the motor physics says; bad commands are refused with the reason and
// the command in force stays; a heading loop closed by the caller at the vehicle level turns the
// vehicle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "swan/common/angles.hpp"
#include "swan/sim/step.hpp"
#include "unit/sim/sim_test_util.hpp"

namespace swan {
namespace {

using swan::testing::CollectingSink;
using swan::testing::LoadPreset;

/// An open-loop run with a constant thrust direction and propeller speed.
const std::vector<std::string> kConstantOpenLoop = {
    "simulation.duration=8",
    "controller.open_loop.prop_mode=speed",
    "controller.open_loop.n0=12",
    "controller.open_loop.n1=12",
    "controller.open_loop.deflection_mode=constant",
    "controller.open_loop.delta_d_deg=6",
    "controller.open_loop.delta_r_deg=-4",
};

std::vector<TelemetryRow> RunAll(Simulation& s, CollectingSink& sink) {
  while (!s.done()) s.Step();
  s.Finish();
  return sink.rows;
}

TEST(ExternalControl, AVehicleCommandEqualToAnOpenLoopScheduleGivesThatRunBitwise) {
  const ScenarioModel m = ScenarioModel::Build(LoadPreset("wobble_duct", kConstantOpenLoop));
  CollectingSink scheduled_sink, vehicle_sink;
  Simulation scheduled(m, &scheduled_sink);
  const std::vector<TelemetryRow> a = RunAll(scheduled, scheduled_sink);

  Simulation vehicle(m, &vehicle_sink, ControlLevel::kVehicle);
  EXPECT_EQ(vehicle.control_level(), ControlLevel::kVehicle);
  VehicleCommand c;
  c.deflection = {DegToRad(6.0), DegToRad(-4.0)};
  c.prop_speed = 12.0;
  vehicle.SetVehicleCommand(c);
  const std::vector<TelemetryRow> b = RunAll(vehicle, vehicle_sink);

  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 50u);
  // The row at t = 0 is written before the first vehicle tick, when the vehicle-level controller
  // still holds its zero command: its thrust reference is 0 there, the schedule's is not.
  const auto thrust_ref = static_cast<std::size_t>(Col::kThrustRef);
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t col = 0; col < a[i].size(); ++col) {
      if (i == 0 && col == thrust_ref) continue;
      ASSERT_EQ(std::memcmp(&a[i][col], &b[i][col], sizeof(double)), 0) << "row " << i << " column " << col;
    }
  }
  // And the run is not trivial: the axis was deflected and the vehicle moved.
  EXPECT_GT(std::abs(b.back()[static_cast<std::size_t>(Col::kDeltaD)]), DegToRad(5.0));
  EXPECT_GT(b.back()[static_cast<std::size_t>(Col::kX)], 1.0);
}

/// A caller's controller that forwards every call to another one (SWAN's, here).
class Forwarding final : public Controller {
 public:
  explicit Forwarding(std::unique_ptr<Controller> inner) : inner_(std::move(inner)) {}
  void Start(const SensorData& s) override {
    ++starts;
    inner_->Start(s);
  }
  void TickVehicle(const SensorData& s) override {
    ++vehicle_ticks;
    inner_->TickVehicle(s);
  }
  void TickServo(const SensorData& s, ActuatorCommand& out) override { inner_->TickServo(s, out); }
  const ControlTelemetry& telemetry() const override { return inner_->telemetry(); }
  int starts{0};
  long vehicle_ticks{0};

 private:
  std::unique_ptr<Controller> inner_;
};

TEST(ExternalControl, ACallersControllerThatForwardsToSwansGivesTheScenarioRunBitwise) {
  const ScenarioModel m = ScenarioModel::Build(LoadPreset("fig8_dock_plus90", {"simulation.duration=30"}));
  CollectingSink own_sink, custom_sink;
  Simulation own(m, &own_sink);
  const std::vector<TelemetryRow> a = RunAll(own, own_sink);
  auto fwd = std::make_unique<Forwarding>(MakeController(m));
  Forwarding* seen = fwd.get();
  Simulation custom(m, std::move(fwd), &custom_sink);
  EXPECT_EQ(custom.control_level(), ControlLevel::kCustom);
  const std::vector<TelemetryRow> b = RunAll(custom, custom_sink);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(std::memcmp(a[i].data(), b[i].data(), sizeof(double) * a[i].size()), 0) << "row " << i;
  }
  EXPECT_EQ(seen->starts, 1);
  EXPECT_EQ(seen->vehicle_ticks, custom.vehicle_ticks());
  custom.Reset();  // the caller's controller is started again, not replaced
  EXPECT_EQ(seen->starts, 2);
}

TEST(ExternalControl, EqualDriveVoltagesSpinTheWristAboutItsAxisWithTheThrustAxisStraight) {
  // Three equal voltages drive the three joints alike: by the wrist's symmetry the platform only
  // turns about the hull axis (the duct spins), the thrust axis stays on the hull axis, and a
  // positive voltage turns the joints the positive way.
  const ScenarioModel m = ScenarioModel::Build(LoadPreset("wobble_duct", {"simulation.duration=3"}));
  Simulation s(m, nullptr, ControlLevel::kDrive);
  ActuatorCommand c;
  c.motor_voltage = Vec3::Constant(6.0);
  c.prop_speed = 0.0;
  s.SetDriveCommand(c);
  const Vec3 theta0 = s.state().theta;
  s.StepFor(2.0);
  const Vec3 moved = s.state().theta - theta0;
  EXPECT_GT(moved.minCoeff(), 0.5);  // rad: the drives turned
  EXPECT_LT(moved.maxCoeff() - moved.minCoeff(), 1e-3 * moved.maxCoeff());
  EXPECT_LT(std::abs(s.outputs().duct_rate), 1e3);
  const Deflection d = ThrustDeflection(s.scratch());
  EXPECT_LT(std::hypot(d.delta_d, d.delta_r), DegToRad(0.05));
  // The voltages applied are the ones commanded (the amplifier passes them through in range).
  EXPECT_EQ(s.outputs().motor_voltage, c.motor_voltage);
  // Reversed voltages turn the joints back.
  c.motor_voltage = Vec3::Constant(-6.0);
  s.SetDriveCommand(c);
  const Vec3 theta1 = s.state().theta;
  s.StepFor(0.5);
  EXPECT_LT((s.state().theta - theta1).maxCoeff(), 0.0);
}

TEST(ExternalControl, BadVehicleCommandsAreRefusedWithTheReasonAndTheCommandInForceStays) {
  const ScenarioModel m = ScenarioModel::Build(LoadPreset("wobble_duct", {"simulation.duration=3"}));
  Simulation s(m, nullptr, ControlLevel::kVehicle);
  const CommandLimits& lim = s.command_limits();
  EXPECT_GT(lim.prop_speed_forward, 0.0);
  EXPECT_GT(lim.prop_speed_reverse, 0.0);
  EXPECT_LT(lim.prop_speed_reverse, lim.prop_speed_forward);  // reverse_ratio < 1
  VehicleCommand good;
  good.deflection = {DegToRad(5.0), 0.0};
  good.prop_speed = 0.5 * lim.prop_speed_forward;
  s.SetVehicleCommand(good);
  auto refused = [&s](VehicleCommand c, const char* expected) {
    try {
      s.SetVehicleCommand(c);
      ADD_FAILURE() << "accepted a command that should be refused: " << expected;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  VehicleCommand c = good;
  c.deflection.delta_d = NAN;
  refused(c, "delta_d = nan is not a finite number");
  c = good;
  c.deflection.delta_r = INFINITY;
  refused(c, "delta_r");
  c = good;
  c.deflection = {DegToRad(30.0), DegToRad(30.0)};  // a 41.4° tilt, beyond the 35° cone
  refused(c, "beyond the wrist's cone limit of 35 deg");
  c = good;
  c.prop_speed = 1.01 * lim.prop_speed_forward;
  refused(c, "prop_speed");
  c = good;
  c.prop_speed = -1.01 * lim.prop_speed_reverse;
  refused(c, "outside the allowed range");
  c = good;
  c.duct = DuctCommandMode::kFixedRate;
  c.duct_rate = 2.0 * m.params.controller.tvc.duct.duct_rate_max;
  refused(c, "duct_rate");
  // The last accepted command is the one flown.
  s.StepFor(1.0);
  EXPECT_DOUBLE_EQ(s.control().delta_d_ref, DegToRad(5.0));
  EXPECT_DOUBLE_EQ(s.command().prop_speed, good.prop_speed);
  // Commands of the other level are a usage error.
  EXPECT_THROW(s.SetDriveCommand(ActuatorCommand{}), std::logic_error);
  EXPECT_THROW(Simulation(m, nullptr, ControlLevel::kCustom), std::invalid_argument);
  EXPECT_THROW(Simulation(m, std::unique_ptr<Controller>(), nullptr), std::invalid_argument);
}

TEST(ExternalControl, BadDriveCommandsAreRefusedAndTheVoltagesInForceStay) {
  const ScenarioModel m = ScenarioModel::Build(LoadPreset("wobble_duct", {"simulation.duration=3"}));
  Simulation s(m, nullptr, ControlLevel::kDrive);
  const double u_max = m.params.controller.tvc.servo.u_max;
  ActuatorCommand good;
  good.motor_voltage = Vec3(1.0, -2.0, 3.0);
  s.SetDriveCommand(good);
  ActuatorCommand c = good;
  c.motor_voltage.y() = NAN;
  EXPECT_THROW(s.SetDriveCommand(c), std::invalid_argument);
  c = good;
  c.motor_voltage.z() = -1.5 * u_max;
  try {
    s.SetDriveCommand(c);
    ADD_FAILURE() << "accepted " << c.motor_voltage.z() << " V";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("motor_voltage[2]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(s.SetVehicleCommand(VehicleCommand{}), std::logic_error);
  s.Step();
  EXPECT_EQ(s.command().motor_voltage, good.motor_voltage);
}

TEST(ExternalControl, AHeadingLoopClosedByTheCallerAtTheVehicleLevelTurnsTheVehicle) {
  // The caller's own heading controller: a proportional-derivative law on the estimate's heading
  // error and yaw rate, δr* = k e − k_d q, clamped inside the wrist's cone, at a fixed propeller
  // speed. Signs: a positive δr points the thrust to starboard (+z_b) behind the centre of mass,
  // a moment about +y_b that turns the nose left, the positive heading sense.
  const ScenarioModel m = ScenarioModel::Build(LoadPreset("fig8_dock_free", {"simulation.duration=60"}));
  Simulation s(m, nullptr, ControlLevel::kVehicle);
  const double target = WrapPi(s.estimate().heading + DegToRad(60.0));
  const double limit = DegToRad(20.0);
  VehicleCommand c;
  c.prop_speed = 0.6 * s.command_limits().prop_speed_forward;
  double worst_late = 0.0;
  while (!s.done()) {
    const double e = WrapPi(target - s.estimate().heading);
    const double r = s.sensors().w_b.y();  // the yaw rate q when level
    c.deflection.delta_r = std::clamp(1.0 * e - 1.5 * r, -limit, limit);
    s.SetVehicleCommand(c);
    s.Step();
    if (s.time() > 40.0) worst_late = std::max(worst_late, std::abs(WrapPi(target - s.truth().heading)));
  }
  EXPECT_EQ(s.Finish().status, RunStatus::kTimeUp);
  EXPECT_LT(RadToDeg(worst_late), 2.0);
}

}  // namespace
}  // namespace swan
